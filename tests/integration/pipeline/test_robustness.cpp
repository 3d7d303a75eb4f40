// End-to-end: a `preprocess:` block makes broken real meshes usable, and `robustness:` variants
// (paper §7.2, Table 1) are retrieved against the clean collection.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include <boost/filesystem.hpp>
#include <nlohmann/json.hpp>

#include <sfx/core/registry.hpp>
#include <sfx/experiment/experiment.hpp>
#include <sfx/mesh/mesh_io.hpp>
#include <sfx/preprocess/degrade.hpp>
#include <sfx/run/pipeline.hpp>

#include "support/temp_dir.hpp"

namespace sfx::testing {
void register_builtin_plugins(sfx::Registrar& registrar);
}

namespace fs = boost::filesystem;
using Catch::Matchers::Contains;

namespace {

std::string real_mesh(int id) { return std::string(SFX_DATASET_DIR) + "/meshes/" + std::to_string(id) + ".off.gz"; }

void write_soup_off(const sfx::PolygonSoup& soup, const fs::path& path) {
  std::ofstream out(path.string());
  out.precision(17);
  out << "OFF\n" << soup.vertices.size() << " " << soup.faces.size() << " 0\n";
  for (const auto& v : soup.vertices) out << v.x << " " << v.y << " " << v.z << "\n";
  for (const auto& f : soup.faces) {
    out << f.size();
    for (auto i : f) out << " " << i;
    out << "\n";
  }
}

sfx::DegradeStep step(const std::string& name, std::map<std::string, sfx::ParamValue> values = {}) {
  const auto* info = sfx::find_degrade_step(name);
  REQUIRE(info);
  sfx::Params p = sfx::default_params(info->schema);
  for (const auto& [k, v] : values) p.set(k, v);
  return {name, p};
}

struct Run {
  sfx::RunResult result;
  nlohmann::json json;
};

Run run(const std::string& text, const fs::path& dir) {
  sfx::PluginRegistry registry;
  registry.add_static(&sfx::testing::register_builtin_plugins);
  auto ex = sfx::parse_experiment_text(text, (dir / "exp.yaml").string());
  sfx::resolve_experiment(ex, registry);
  sfx::RunOptions opts;
  opts.threads = 2;
  opts.quiet = true;
  opts.log = [](const std::string&) {};
  Run r{sfx::run_experiment(ex, registry, opts), {}};
  std::ifstream in((dir / "out" / "results.json").string());
  if (in) r.json = nlohmann::json::parse(in);
  return r;
}

// Three SHREC classes, four models each; the first model of each class is damaged on disk.
std::string damaged_dataset(const fs::path& dir) {
  std::ostringstream csv;
  csv << "file,class\n";
  int k = 0;
  for (int base : {1, 21, 121}) {
    const std::string klass = base == 1 ? "human" : base == 21 ? "cup" : "octopus";
    for (int j = 0; j < 4; ++j) {
      if (j == 0) {
        const auto mesh = sfx::load_mesh(real_mesh(base));
        std::vector<sfx::DegradeStep> steps;
        if (k == 0) steps = {step("punch-holes", {{"count", std::int64_t{2}}, {"max_radius", 0.02}})};
        if (k == 1) steps = {step("split-components")};
        if (k == 2) steps = {step("flip-faces", {{"fraction", 0.3}}), step("to-soup")};
        const auto name = "broken-" + std::to_string(base) + ".off";
        write_soup_off(sfx::degrade(mesh, steps), dir / name);
        csv << name << "," << klass << "\n";
        ++k;
      } else {
        csv << real_mesh(base + j) << "," << klass << "\n";
      }
    }
  }
  std::ofstream((dir / "classes.csv").string()) << csv.str();
  return (dir / "classes.csv").string();
}

const std::string kHead = "sfx: 1\nname: t\n";
std::string body(const fs::path& dir) {
  return "dataset: {root: " + dir.string() +
         ", classes: classes.csv}\n"
         "mappings:\n  f1: barycenter-distance\n"
         "measurings:\n  area: area\n  rmin: radius-min\n"
         "distances:\n  match: matching\n"
         "descriptors:\n  - {mapping: f1, measuring: all, distance: match}\n"
         "output: {dir: " +
         (dir / "out").string() + ", report: false, diagrams: false}\n";
}

}  // namespace

TEST_CASE("a preprocess block repairs holes, extra shells and soups, without it they fail with a remedy",
          "[pipeline][preprocess][dataset]") {
  const sfx::testing::TempDir dir_scratch("robust-prep");
  const fs::path dir = dir_scratch.path();
  damaged_dataset(dir);

  auto strict = run(kHead + body(dir), dir);
  CHECK(strict.result.exit_code == 3);
  REQUIRE(strict.result.failures.size() == 3);
  for (const auto& f : strict.result.failures) CHECK_THAT(f.model, Contains("broken-"));
  CHECK_THAT(strict.result.failures[0].message, Contains("fill-holes"));  // broken-1: holes
  CHECK_THAT(strict.result.failures[2].message, Contains("components"));  // broken-21: extra shell
  CHECK_THAT(strict.result.failures[1].message, Contains("orient"));      // broken-121: flipped soup

  fs::remove_all(dir / "out");
  const std::string prep = "preprocess:\n  - orient\n  - fill-holes\n  - components\n";
  auto fixed = run(kHead + prep + body(dir), dir);
  CHECK(fixed.result.exit_code == 0);
  CHECK(fixed.result.failures.empty());
  for (const auto& d : fixed.result.descriptors) CHECK(d.models.size() == 12);
  // What each step changed is recorded per model.
  std::map<std::string, nlohmann::json> by_name;
  for (const auto& m : fixed.json["dataset"]["models"]) by_name[m["name"]] = m;
  REQUIRE(by_name.count("broken-1.off"));
  const auto& holes = by_name["broken-1.off"]["preprocess"];
  REQUIRE(holes.size() == 3);
  CHECK(holes[1]["step"] == "fill-holes");
  CHECK(holes[1]["changes"]["holes_filled"].get<double>() == 2);
  CHECK(by_name["broken-21.off"]["preprocess"][2]["changes"]["components_dropped"].get<double>() == 1);
  CHECK(by_name["broken-121.off"]["preprocess"][0]["changes"]["vertices_merged"].get<double>() > 0);
  CHECK(fixed.json["preprocess"].size() == 3);

  // The rerun takes everything, reports included, from the cache.
  auto again = run(kHead + prep + body(dir), dir);
  CHECK(again.result.computed == 0);
  CHECK(again.json["dataset"]["models"] == fixed.json["dataset"]["models"]);

  // merge-by-hull keeps the split-off shell: joined to the cup by a bridge (or united where they touch).
  fs::remove_all(dir / "out");
  const std::string merge =
      "preprocess:\n  - orient\n  - fill-holes\n  - components: {policy: merge-by-hull, max_gap: 1}\n";
  auto merged = run(kHead + merge + body(dir), dir);
  for (const auto& f : merged.result.failures) UNSCOPED_INFO(f.model << ": " << f.message);
  CHECK(merged.result.exit_code == 0);
  CHECK(merged.result.failures.empty());
  for (const auto& d : merged.result.descriptors) CHECK(d.models.size() == 12);
  by_name.clear();
  for (const auto& m : merged.json["dataset"]["models"]) by_name[m["name"]] = m;
  const auto& shells = by_name["broken-21.off"]["preprocess"][2];
  CHECK(shells["step"] == "components");
  CHECK(shells["changes"]["components_found"].get<double>() >= 2);
  CHECK(shells["changes"]["components_dropped"].get<double>() == 0);
  CHECK(shells["changes"]["bridges"].get<double>() + shells["changes"]["unions"].get<double>() >= 1);
  // SHREC cup 21 intersects itself, which blocks the hull's boolean union: a tube joins instead.
  CHECK(shells["changes"]["tubes"].get<double>() == 1);
  CHECK(merged.json["preprocess"][2]["params"]["policy"] == "merge-by-hull");
}

TEST_CASE("robustness variants query the clean collection in place of their originals",
          "[pipeline][robustness][dataset]") {
  const sfx::testing::TempDir dir_scratch("robust-rob");
  const fs::path dir = dir_scratch.path();
  std::ostringstream csv;
  csv << "file,class\n";
  for (int base : {1, 21, 121})
    for (int k = 0; k < 4; ++k)
      csv << real_mesh(base + k) << "," << (base == 1 ? "human" : base == 21 ? "cup" : "octopus") << "\n";
  std::ofstream((dir / "classes.csv").string()) << csv.str();
  const std::string rob =
      "robustness:\n  variants:\n"
      "    jitter: {degrade: [{noise: {amplitude: 1.0e-7}}]}\n"
      "    simplified: {degrade: [{simplify: {vertex_fraction: 0.1}}]}\n"
      "    holes: {degrade: [{punch-holes: {count: 2, max_radius: 0.02}}], preprocess: [fill-holes]}\n";
  auto r = run(kHead + body(dir) + rob, dir);
  REQUIRE(r.result.exit_code == 0);
  const auto& rr = r.result.robustness;
  REQUIRE(rr.enabled);
  REQUIRE(rr.entries.size() == 3 * 2);
  for (const auto& e : rr.entries) {
    INFO(e.variant << " " << e.descriptor);
    REQUIRE(e.models.size() == 12);
    // The clean scores of the same queries are the clean run's (every model is a query here).
    const auto& d = *std::find_if(r.result.descriptors.begin(), r.result.descriptors.end(),
                                  [&](const sfx::DescriptorResult& x) { return x.descriptor.id() == e.descriptor; });
    CHECK(e.clean.pr_area == Approx(d.metrics.pr_area).epsilon(1e-12));
    CHECK(e.clean.nn == Approx(d.metrics.nn).epsilon(1e-12));
    for (const auto& m : e.models) {
      CHECK(m.to_original >= 0);
      CHECK(m.original_rank >= 1);
      CHECK(m.original_rank <= 11);
    }
  }
  // A perturbation far below the mesh resolution: every copy finds its original first, at a
  // distance far below any distance between two different models (Table 1's identity row).
  for (const auto& e : rr.entries) {
    if (e.variant != "jitter") continue;
    CHECK(e.identified == 1.0);
    for (const auto& m : e.models) CHECK(m.to_original < 0.01 * m.nearest_same);
    CHECK(e.degraded.pr_area == Approx(e.clean.pr_area).margin(1e-9));
  }
  // Table 1's robustness claim for simplification: a 10% simplification stays nearer its original
  // than the nearest model of another class, for most models.
  for (const auto& e : rr.entries) {
    if (e.variant != "simplified") continue;
    std::size_t nearer = 0;
    for (const auto& m : e.models) nearer += m.to_original < m.nearest_other;
    INFO(e.descriptor);
    CHECK(nearer >= 9);
  }
  CHECK(fs::exists(dir / "out" / "robustness.csv"));
  CHECK(fs::exists(dir / "out" / "robustness_models.csv"));
  REQUIRE(r.json["robustness"]["entries"].size() == 6);
  CHECK(r.json["robustness"]["variants"][2]["models"][0]["repair"][0]["step"] == "fill-holes");

  auto again = run(kHead + body(dir) + rob, dir);
  CHECK(again.result.computed == 0);
  CHECK(again.json["robustness"] == r.json["robustness"]);
}
