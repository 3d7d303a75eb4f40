// Writes the sample run's report to OUTPUT.html for scripts/check_report.sh, which opens it in
// headless Chromium. PER_CLASS (default 5) models per class; 100 gives a 401-model heatmap.
// --broken gives the recall chart an unknown mark type, to show that the checker notices.
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include <sfx/report/report.hpp>

#include "sample_run.hpp"

int main(int argc, char** argv) {
  std::string out_path;
  std::size_t per_class = 5;
  bool broken = false;
  try {
    for (int k = 1; k < argc; ++k) {
      const std::string arg = argv[k];
      if (arg == "--broken")
        broken = true;
      else if (out_path.empty())
        out_path = arg;
      else
        per_class = std::stoul(arg);
    }
    if (out_path.empty()) {
      std::cerr << "usage: " << argv[0] << " OUTPUT.html [PER_CLASS] [--broken]\n";
      return 2;
    }
    if (per_class < 3) throw std::invalid_argument("PER_CLASS must be at least 3 (2 training models + 1 test)");
    const auto s = sfx::testing::make_sample_run(true, per_class);
    std::string html = sfx::render_report(s.results, s.run);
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
