// Writes the sample run's report to OUTPUT.html for scripts/check_report.sh, which opens it in
// headless Chromium. PER_CLASS (default 5) models per class; 100 gives a 401-model heatmap.
// --descriptors N: N descriptors instead of 3 (the legends and grids of a big run).
// --from-results RESULTS.json renders that run's results document instead (with the dataset it
// names but no matrices or size functions, so without the distance heatmap and diagrams): the
// charts and legends of a real run, checked without re-running it.
// --broken gives the recall chart an unknown mark type, to show that the checker notices.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include <sfx/report/report.hpp>

#include "sample_run.hpp"

namespace {

// The run as far as results.json tells it: its dataset's models and classes.
sfx::RunResult run_of(const nlohmann::ordered_json& results) {
  sfx::RunResult run;
  const auto& ds = results.at("dataset");
  run.dataset.root = ds.value("root", "");
  for (const auto& c : ds.at("classes")) run.dataset.class_names.push_back(c.get<std::string>());
  const auto& names = run.dataset.class_names;
  for (const auto& m : ds.at("models")) {
    const std::string cls = m.value("class", "");
    const auto it = std::find(names.begin(), names.end(), cls);
    run.dataset.models.push_back(
        {m.at("name").get<std::string>(), "", it == names.end() ? -1 : static_cast<int>(it - names.begin()), ""});
  }
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_path, from_results;
  std::size_t per_class = 5, descriptors = 3;
  bool broken = false;
  try {
    for (int k = 1; k < argc; ++k) {
      const std::string arg = argv[k];
      if (arg == "--broken")
        broken = true;
      else if (arg == "--from-results" && k + 1 < argc)
        from_results = argv[++k];
      else if (arg == "--descriptors" && k + 1 < argc)
        descriptors = std::stoul(argv[++k]);
      else if (out_path.empty())
        out_path = arg;
      else
        per_class = std::stoul(arg);
    }
    if (out_path.empty()) {
      std::cerr << "usage: " << argv[0]
                << " OUTPUT.html [PER_CLASS] [--descriptors N] [--from-results RESULTS.json] [--broken]\n";
      return 2;
    }
    if (per_class < 3) throw std::invalid_argument("PER_CLASS must be at least 3 (2 training models + 1 test)");
    std::string html;
    if (!from_results.empty()) {
      std::ifstream in(from_results, std::ios::binary);
      if (!in) throw std::runtime_error(from_results + ": cannot read the results document");
      const auto results = nlohmann::ordered_json::parse(in);
      html = sfx::render_report(results, run_of(results));
    } else {
      const auto s = sfx::testing::make_sample_run(true, per_class, descriptors);
      html = sfx::render_report(s.results, s.run);
    }
    if (broken) {
      const std::string good = "\"mark\":{\"type\":\"bar\"}";  // first one: chart-recall
      const auto at = html.find(good);
      if (at == std::string::npos) throw std::runtime_error("--broken: no bar mark in the page");
      html.replace(at, good.size(), "\"mark\":{\"type\":\"no-such-mark\"}");
    }
    std::ofstream out(out_path, std::ios::binary | std::ios::trunc);
    out << html;
    if (!out.flush()) {
      std::cerr << out_path << ": cannot write the page\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "report_sample: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
