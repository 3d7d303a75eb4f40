// End-to-end runs of the executor on small real datasets: outputs, cache reuse, exact
// invalidation, dataset faults, determinism.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include <sys/stat.h>

#include <boost/filesystem.hpp>
#include <nlohmann/json.hpp>

#include <sfx/core/registry.hpp>
#include <sfx/experiment/experiment.hpp>
#include <sfx/mesh/mesh_io.hpp>
#include <sfx/persistence/diagram_io.hpp>
#include <sfx/persistence/distances.hpp>
#include <sfx/run/pipeline.hpp>

#include "support/shapes.hpp"
#include "support/temp_dir.hpp"

namespace sfx::testing {
void register_builtin_plugins(sfx::Registrar& registrar);
}

namespace fs = boost::filesystem;

namespace {

std::string real_mesh(int id) { return std::string(SFX_DATASET_DIR) + "/meshes/" + std::to_string(id) + ".off.gz"; }

// Four models of each of three SHREC classes, by absolute path.
std::string small_classes(const fs::path& dir, const std::vector<std::pair<std::string, std::string>>& extra = {}) {
  std::ostringstream csv;
  csv << "file,class\n";
  for (int base : {1, 21, 121})
    for (int k = 0; k < 4; ++k)
      csv << real_mesh(base + k) << "," << (base == 1 ? "human" : base == 21 ? "cup" : "octopus") << "\n";
  for (const auto& [file, klass] : extra) csv << file << "," << klass << "\n";
  std::ofstream((dir / "classes.csv").string()) << csv.str();
  return (dir / "classes.csv").string();
}

std::string experiment_text(const fs::path& dir, const std::string& samples = "8") {
  return "sfx: 1\nname: t\ndataset: {root: " + dir.string() +
         ", classes: classes.csv}\n"
         "mappings:\n  f1: barycenter-distance\n  f3: {plugin: integral-geodesic, params: {samples: " +
         samples +
         "}}\n"
         "measurings:\n  area: area\n  rmin: radius-min\n"
         "distances:\n  match: matching\n"
         "sweep: {mappings: all, measurings: all, distance: match, training: {per_class: 2, seed: 3}}\n"
         "fusion: {top2: {members: {top: 2}, normalize: mean, weights: learned}}\n"
         "output: {dir: " +
         (dir / "out").string() + ", report: false, binary_diagrams: compact}\n";
}

// `text` with its first `from` replaced by `to` (which must be there).
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

// experiment_text() with its sweep line replaced by `replacement` (e.g. a descriptors: list).
std::string without_sweep(const fs::path& dir, const std::string& replacement) {
  std::string text = experiment_text(dir);
  const std::size_t fusion = text.find("fusion:");  // it fuses the sweep's top 2
  text = edited(text, text.substr(fusion, text.find('\n', fusion) + 1 - fusion), "");
  const std::size_t sweep = text.find("sweep:");
  return edited(text, text.substr(sweep, text.find('\n', sweep) - sweep), replacement);
}

struct Run {
  sfx::RunResult result;
  nlohmann::json json;
};

Run run(const std::string& text, const fs::path& dir, int threads = 2, bool strict = false) {
  sfx::PluginRegistry registry;
  registry.add_static(&sfx::testing::register_builtin_plugins);
  auto ex = sfx::parse_experiment_text(text, (dir / "exp.yaml").string());
  sfx::resolve_experiment(ex, registry);
  sfx::RunOptions opts;
  opts.threads = threads;
  opts.quiet = true;
  opts.strict = strict;
  opts.log = [](const std::string&) {};
  Run r{sfx::run_experiment(ex, registry, opts), {}};
  std::ifstream in((dir / "out" / "results.json").string());
  if (in) r.json = nlohmann::json::parse(in);
  return r;
}

const sfx::DescriptorResult& descriptor(const sfx::RunResult& r, const std::string& id) {
  for (const auto& d : r.descriptors)
    if (d.descriptor.id() == id) return d;
  FAIL("no descriptor " << id);
  throw;
}

}  // namespace

TEST_CASE("a run writes every output, a rerun computes nothing, a changed parameter recomputes only its part",
          "[pipeline]") {
  const sfx::testing::TempDir dir_scratch("pipeline-cache");
  const fs::path dir = dir_scratch.path();
  small_classes(dir);
  auto first = run(experiment_text(dir), dir);
  REQUIRE(first.result.exit_code == 0);
  CHECK(first.result.failures.empty());
  CHECK(first.result.computed == 12 * 4);
  CHECK(first.result.cached == 0);
  for (const char* f : {"results.json", "metrics.csv", "per_class.csv", "sweep.csv", "cache.sqlite"})
    CHECK(fs::exists(dir / "out" / f));
  CHECK(fs::exists(dir / "out" / "matrices" / "f3__rmin__match.txt"));
  CHECK(fs::exists(dir / "out" / "matrices" / "f3__rmin__match.bin"));
  CHECK(fs::exists(dir / "out" / "diagrams" / "f3__rmin__match" / "1.txt"));
  REQUIRE(first.json["descriptors"].size() == 5);  // the sweep's four and the fusion of its top 2
  for (const auto& d : first.json["descriptors"]) {
    if (d["kind"] == "fusion") continue;
    const double pr = d["metrics"]["pr_area"];
    CHECK(pr > 0.0);
    CHECK(pr <= 1.0);
    CHECK(d["mean_descriptor_bytes"].get<double>() <= 1024);
    CHECK(d["max_compact_descriptor_bytes"].get<double>() <= 1024);
    CHECK(d["max_compact_descriptor_bytes"].get<double>() <= d["max_descriptor_bytes"].get<double>());
  }
  // The compact binary diagrams decode to the text diagrams rounded to binary32, within the bound.
  for (const char* model : {"1", "21", "121"}) {
    const fs::path base = dir / "out" / "diagrams" / "f3__rmin__match" / model;
    std::ifstream text_in((base.string() + ".txt")), bin_in((base.string() + ".sfxd"), std::ios::binary);
    REQUIRE(bin_in);
    const std::string text((std::istreambuf_iterator<char>(text_in)), {});
    const std::string bytes((std::istreambuf_iterator<char>(bin_in)), {});
    const sfx::SizeFunction exact = sfx::parse_diagram_text(text, base.string() + ".txt");
    sfx::DescriptorEncoding found = sfx::DescriptorEncoding::exact;
    const sfx::SizeFunction compact = sfx::decode_size_function(bytes, &found);
    CHECK(found == sfx::DescriptorEncoding::compact_single);
    CHECK(bytes == sfx::encode_size_function(exact, sfx::DescriptorEncoding::compact_single));
    CHECK(sfx::matching_distance(exact, compact) <= sfx::compact_single_error_bound(exact) * (1 + 1e-9));
  }
  // Matrices are symmetric with a zero diagonal; a model is at distance 0 from itself only.
  const auto& m = descriptor(first.result, "f1/area/match").matrix;
  for (std::size_t i = 0; i < m.count; ++i) {
    CHECK(m(i, i) == 0);
    for (std::size_t j = 0; j < m.count; ++j) CHECK(m(i, j) == m(j, i));
  }
  // The text matrix reads back to exactly the binary one and to the matrix in memory.
  {
    std::ifstream txt_in((dir / "out" / "matrices" / "f1__area__match.txt").string());
    std::ifstream bin_in((dir / "out" / "matrices" / "f1__area__match.bin").string(), std::ios::binary);
    const std::string bin((std::istreambuf_iterator<char>(bin_in)), {});
    REQUIRE(bin.size() == 16 + 8 * m.count * m.count);
    std::string line;
    std::size_t row = 0;
    while (std::getline(txt_in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream values(line);
      for (std::size_t j = 0; j < m.count; ++j) {
        std::string token;
        REQUIRE(values >> token);
        const double v = std::strtod(token.c_str(), nullptr);
        double stored = 0;
        std::memcpy(&stored, bin.data() + 16 + 8 * (row * m.count + j), 8);
        CHECK(v == stored);
        CHECK(v == m(row, j));
      }
      ++row;
    }
    CHECK(row == m.count);
  }
  // Sweep: two training models per class, ranked, best first.
  REQUIRE(first.json["sweep"]["ranking"].size() == 4);
  CHECK(first.json["sweep"]["training_models"].size() == 6);
  CHECK(first.json["sweep"]["test_models"] == 6);
  // The cycles of each graph equal the mesh's genus (stats.csv of the dataset).
  std::map<std::string, int> genus;
  {
    std::ifstream stats(std::string(SFX_DATASET_DIR) + "/stats.csv");
    std::string line;
    std::getline(stats, line);
    while (std::getline(stats, line)) {
      std::vector<std::string> cols;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) cols.push_back(c);
      genus[std::string(SFX_DATASET_DIR) + "/" + cols[0]] = std::stoi(cols[7]);
    }
  }
  for (const auto& model : first.json["dataset"]["models"]) {
    REQUIRE(genus.count(model["name"]));
    for (const auto& [id, g] : model["graphs"].items()) CHECK(g["cycles"] == genus[model["name"]]);
  }

  // A rerun that changes nothing leaves the per-descriptor files alone (same inode: not rewritten).
  auto inode = [](const fs::path& p) {
    struct stat st {};
    REQUIRE(::stat(p.string().c_str(), &st) == 0);
    return st.st_ino;
  };
  const fs::path f3_diagram = dir / "out" / "diagrams" / "f3__rmin__match" / "1.txt";
  const fs::path f1_matrix = dir / "out" / "matrices" / "f1__area__match.txt";
  const auto diagram_inode = inode(f3_diagram), matrix_inode = inode(f1_matrix);
  auto second = run(experiment_text(dir), dir);
  CHECK(inode(f3_diagram) == diagram_inode);
  CHECK(inode(f1_matrix) == matrix_inode);
  CHECK(second.result.computed == 0);
  CHECK(second.result.cached == 12 * 4);
  auto strip = [](nlohmann::json j) {
    j.erase("timings");
    j.erase("cache");
    return j;
  };
  CHECK(strip(first.json) == strip(second.json));

  // f3's parameter changes: exactly the f3 size functions (9 models × 2 measurings) are recomputed.
  auto third = run(experiment_text(dir, "12"), dir);
  CHECK(third.result.computed == 12 * 2);
  CHECK(third.result.cached == 12 * 2);
  CHECK(third.result.graphs_built == 12);  // the new f3 graphs only
  CHECK(third.result.graphs_cached == 0);
  // ... and a changed one does rewrite them: every f3 diagram file holds the new size function.
  {
    const auto& d = descriptor(third.result, "f3/rmin/match");
    for (std::size_t k = 0; k < d.models.size(); ++k) {
      const std::string name = fs::path(third.result.dataset.models[d.models[k]].name).filename().string();
      std::ifstream in(
          (dir / "out" / "diagrams" / "f3__rmin__match" / (name.substr(0, name.find('.')) + ".txt")).string());
      const std::string text((std::istreambuf_iterator<char>(in)), {});
      CHECK(text == sfx::to_diagram_text(d.size_functions[k]));
    }
  }

  // A new measuring function reuses every cached skeletal graph (f1 and the new f3): none is rebuilt,
  // and its size functions equal those computed from freshly built graphs.
  std::string more = experiment_text(dir, "12");
  more.replace(more.find("  rmin: radius-min\n"), 19, "  rmin: radius-min\n  rmax: radius-max\n");
  auto fourth = run(more, dir);
  CHECK(fourth.result.computed == 12 * 2);
  CHECK(fourth.result.graphs_built == 0);
  CHECK(fourth.result.graphs_cached == 12 * 2);
  const sfx::testing::TempDir fresh_dir_scratch("pipeline-cache-fresh");
  const fs::path fresh_dir = fresh_dir_scratch.path();
  small_classes(fresh_dir);
  std::string fresh_text = more;
  for (auto pos = fresh_text.find(dir.string()); pos != std::string::npos; pos = fresh_text.find(dir.string()))
    fresh_text.replace(pos, dir.string().size(), fresh_dir.string());
  auto fresh = run(fresh_text, fresh_dir);
  CHECK(fresh.result.graphs_built == 12 * 2);
  for (const char* id : {"f1/rmax/match", "f3/rmax/match"}) {
    const auto& a = descriptor(fourth.result, id);
    const auto& b = descriptor(fresh.result, id);
    REQUIRE(a.size_functions.size() == b.size_functions.size());
    for (std::size_t k = 0; k < a.size_functions.size(); ++k) {
      CHECK(a.size_functions[k].cornerpoints == b.size_functions[k].cornerpoints);
      CHECK(a.size_functions[k].cornerlines == b.size_functions[k].cornerlines);
    }
  }
  fs::remove_all(fresh_dir);
  fs::remove_all(dir);
}

TEST_CASE("a dataset with broken models completes for the good ones, lists each failure, and exits 3",
          "[pipeline][faults]") {
  const sfx::testing::TempDir dir_scratch("pipeline-faults");
  const fs::path dir = dir_scratch.path();
  std::ofstream((dir / "empty.off").string()) << "";
  std::ofstream((dir / "truncated.off").string()) << "OFF\n4 4 0\n0 0 0\n1 0 0\n";
  std::ofstream((dir / "nan.off").string())
      << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 nan 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  std::ofstream((dir / "open.off").string()) << "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n";
  small_classes(dir, {{(dir / "missing.off").string(), "cup"},
                      {(dir / "empty.off").string(), "cup"},
                      {(dir / "truncated.off").string(), "human"},
                      {(dir / "nan.off").string(), "human"},
                      {(dir / "open.off").string(), "octopus"}});
  auto bad = run(experiment_text(dir), dir);
  CHECK(bad.result.exit_code == 3);
  REQUIRE(bad.result.failures.size() == 5);
  for (const auto& f : bad.result.failures) {
    CHECK(f.stage == "load");
    CHECK_FALSE(f.message.empty());
  }
  REQUIRE(bad.json["failures"].size() == 5);

  // The good models' results equal those of a run without the bad ones.
  const sfx::testing::TempDir clean_dir_scratch("pipeline-clean");
  const fs::path clean_dir = clean_dir_scratch.path();
  small_classes(clean_dir);
  auto clean = run(experiment_text(clean_dir), clean_dir);
  REQUIRE(clean.result.exit_code == 0);
  for (const auto& id : {"f1/area/match", "f3/rmin/match"}) {
    const auto& a = descriptor(bad.result, id);
    const auto& b = descriptor(clean.result, id);
    CHECK(a.models.size() == b.models.size());
    CHECK(a.matrix.values == b.matrix.values);
    CHECK(a.metrics.pr_area == b.metrics.pr_area);
  }

  // --strict stops at the first failure.
  auto strict = run(experiment_text(dir), dir, 1, true);
  CHECK(strict.result.exit_code == 1);
  CHECK_FALSE(strict.result.failures.empty());
  fs::remove_all(dir);
  fs::remove_all(clean_dir);
}

TEST_CASE("a rerun leaves no output of an earlier run that it does not produce, and writes results.json last",
          "[pipeline][outputs]") {
  const sfx::testing::TempDir dir_scratch("pipeline-leftovers");
  const fs::path dir = dir_scratch.path();
  fs::copy_file(real_mesh(2), dir / "h2.off.gz");
  std::ofstream((dir / "classes.csv").string()) << "file,class\n"
                                                << real_mesh(1) << ",human\nh2.off.gz,human\n"
                                                << real_mesh(21) << ",cup\n"
                                                << real_mesh(22) << ",cup\n";
  auto text = [&](const std::string& mappings) {
    return "sfx: 1\nname: t\ndataset: {root: " + dir.string() + ", classes: classes.csv}\nmappings: {" + mappings +
           "}\nmeasurings: {area: area}\ndistances: {match: matching}\n"
           "descriptors: [{mapping: all, measuring: area, distance: match}]\n"
           "output: {dir: " +
           (dir / "out").string() + ", report: false, binary_diagrams: exact}\n";
  };
  const fs::path out = dir / "out";
  REQUIRE(run(text("f1: barycenter-distance, f2: bounding-sphere-distance"), dir).result.exit_code == 0);
  REQUIRE(fs::exists(out / "matrices" / "f2__area__match.bin"));
  REQUIRE(fs::exists(out / "diagrams" / "f2__area__match" / "h2.sfxd"));
  REQUIRE(fs::exists(out / "diagrams" / "f1__area__match" / "h2.txt"));
  std::ofstream((out / "matrices" / "notes.md").string()) << "mine\n";  // not sfx's: stays

  // f2 dropped, and h2 now fails to load.
  std::ofstream((dir / "h2.off.gz").string(), std::ios::trunc) << "OFF\n";
  auto second = run(text("f1: barycenter-distance"), dir);
  REQUIRE(second.result.exit_code == 3);
  CHECK_FALSE(fs::exists(out / "matrices" / "f2__area__match.bin"));
  CHECK_FALSE(fs::exists(out / "matrices" / "f2__area__match.txt"));
  CHECK_FALSE(fs::exists(out / "diagrams" / "f2__area__match"));
  CHECK_FALSE(fs::exists(out / "diagrams" / "f1__area__match" / "h2.txt"));
  CHECK_FALSE(fs::exists(out / "diagrams" / "f1__area__match" / "h2.sfxd"));
  CHECK(fs::exists(out / "diagrams" / "f1__area__match" / "1.txt"));
  CHECK(fs::exists(out / "matrices" / "f1__area__match.bin"));
  CHECK(fs::exists(out / "matrices" / "notes.md"));
  // Written last: nothing of the set is newer than results.json.
  const auto stamp = fs::last_write_time(out / "results.json");
  for (fs::recursive_directory_iterator it(out), end; it != end; ++it)
    if (fs::is_regular_file(it->path()) && it->path().filename() != "cache.sqlite" &&
        it->path().filename().string().rfind("cache.sqlite", 0) != 0 && it->path().filename() != "notes.md")
      CHECK(fs::last_write_time(it->path()) <= stamp);
}

TEST_CASE("results do not depend on the thread count", "[pipeline][determinism]") {
  const sfx::testing::TempDir dir1_scratch("pipeline-j1"), dir2_scratch("pipeline-j2");
  const fs::path dir1 = dir1_scratch.path(), dir2 = dir2_scratch.path();
  small_classes(dir1);
  small_classes(dir2);
  auto a = run(experiment_text(dir1), dir1, 1);
  auto b = run(experiment_text(dir2), dir2, 2);
  for (auto* j : {&a.json, &b.json}) {
    j->erase("timings");
    (*j)["dataset"].erase("root");
    (*j)["experiment"].erase("file");
  }
  CHECK(a.json.dump() == b.json.dump());
  fs::remove_all(dir1);
  fs::remove_all(dir2);
}

TEST_CASE("every experiment file shipped in configs/ parses and resolves against the built-in plugins", "[pipeline]") {
  // Resolution checks every plugin name and parameter, so a renamed plugin or parameter that a
  // shipped file still uses fails here rather than in a user's first run.
  std::vector<std::string> files;
  for (fs::recursive_directory_iterator it(fs::path(SFX_SOURCE_DIR) / "configs"), end; it != end; ++it)
    if (it->path().extension() == ".yaml") files.push_back(it->path().string());
  std::sort(files.begin(), files.end());
  CHECK(files.size() >= 6);
  for (const std::string& file : files) {
    INFO(file);
    sfx::PluginRegistry registry;
    registry.add_static(&sfx::testing::register_builtin_plugins);
    sfx::Experiment ex = sfx::parse_experiment(file);
    CHECK_NOTHROW(sfx::resolve_experiment(ex, registry));
    CHECK_FALSE(ex.descriptors.empty());
  }
}

TEST_CASE("a plugin's own parameter check is reported at its entry in the experiment file", "[pipeline]") {
  // The schema allows internal_p in [0, inf) (0 is the max-norm); the plugin refuses (0, 1).
  const sfx::testing::TempDir dir_scratch("pipeline-plugin-check");
  const fs::path dir = dir_scratch.path();
  small_classes(dir);
  const std::string distances = "distances:\n  match: matching\n";
  const std::string text =
      edited(experiment_text(dir), distances, distances + "  w: {plugin: wasserstein, params: {internal_p: 0.5}}\n");
  CHECK_THROWS_WITH(run(text, dir), Catch::Contains("exp.yaml:12:") && Catch::Contains("w (plugin wasserstein)") &&
                                        Catch::Contains("internal_p") && Catch::Contains("use 0 (max-norm)"));
}

TEST_CASE("dataset.max_faces refuses the same models whether or not their descriptors are cached", "[pipeline]") {
  const sfx::testing::TempDir dir_scratch("pipeline-max-faces");
  const fs::path dir = dir_scratch.path();
  small_classes(dir);
  const std::string text = without_sweep(dir, "descriptors: [{mapping: f1, measuring: all, distance: match}]");
  REQUIRE(run(text, dir).result.exit_code == 0);
  // Of the twelve meshes, the four cups (30004 to 30492 triangles) and octopus 123 (30982) have
  // more than 30000 triangles.
  const std::string limited = edited(text, "classes: classes.csv}", "classes: classes.csv, max_faces: 30000}");
  const auto cached = run(limited, dir);
  CHECK(cached.result.exit_code == 3);
  REQUIRE(cached.result.failures.size() == 5);
  for (const auto& f : cached.result.failures) CHECK_THAT(f.message, Catch::Contains("the limit of 30000"));
  fs::remove_all(dir / "out");
  const auto uncached = run(limited, dir);
  CHECK(uncached.result.exit_code == 3);
  REQUIRE(uncached.result.failures.size() == 5);
  for (std::size_t k = 0; k < 5; ++k) {
    CHECK(uncached.result.failures[k].model == cached.result.failures[k].model);
    CHECK_THAT(uncached.result.failures[k].message, Catch::Contains("the limit of 30000"));
  }
}

TEST_CASE("a training set of listed models is scored whatever the dataset indices of its classes", "[pipeline]") {
  // The two octopuses are class 2 of the dataset: a 2-model training set used to be refused
  // because retrieval numbers classes within the collection it scores.
  const sfx::testing::TempDir dir_scratch("pipeline-training-models");
  const fs::path dir = dir_scratch.path();
  small_classes(dir);
  const std::string text = edited(experiment_text(dir), "training: {per_class: 2, seed: 3}",
                                  "training: {models: [" + real_mesh(121) + ", " + real_mesh(122) + "]}");
  const auto r = run(text, dir);
  REQUIRE(r.result.exit_code == 0);
  REQUIRE_FALSE(r.result.sweep.ranking.empty());
  for (const auto& e : r.result.sweep.ranking) {
    CHECK(e.training.queries == 2);
    REQUIRE(e.training.per_class.size() == 3);
    CHECK(e.training.per_class[2].queries == 2);  // the octopus class, at its dataset index
    CHECK(e.training.per_class[0].queries == 0);
    CHECK(e.test.queries == 10);
  }
}

TEST_CASE("a class with a single model is reported, with the class name it probably meant", "[pipeline]") {
  const sfx::testing::TempDir dir_scratch("pipeline-single-class");
  const fs::path dir = dir_scratch.path();
  small_classes(dir, {{real_mesh(25), "Cup"}});
  const std::string text = without_sweep(dir, "descriptors: [{mapping: f1, measuring: area, distance: match}]");
  sfx::PluginRegistry registry;
  registry.add_static(&sfx::testing::register_builtin_plugins);
  auto ex = sfx::parse_experiment_text(text, (dir / "exp.yaml").string());
  sfx::resolve_experiment(ex, registry);
  sfx::RunOptions opts;
  opts.quiet = true;
  std::vector<std::string> lines;
  opts.log = [&](const std::string& s) { lines.push_back(s); };
  const auto r = sfx::run_experiment(ex, registry, opts);
  CHECK(r.exit_code == 0);
  std::size_t warnings = 0;
  for (const auto& l : lines)
    if (l.find("class 'Cup' has a single model") != std::string::npos) {
      ++warnings;
      CHECK_THAT(l, Catch::Contains("it is ranked but not scored as a query; did you mean 'cup'?"));
    }
  CHECK(warnings == 1);
}

TEST_CASE("when every descriptor fails on every model the error gives the first failure, not a retrieval error",
          "[pipeline]") {
  const sfx::testing::TempDir dir_scratch("pipeline-all-fail");
  const fs::path dir = dir_scratch.path();
  small_classes(dir);
  const std::string text =
      without_sweep(dir, "skeleton: {levels: [1e9]}\ndescriptors: [{mapping: f1, measuring: area, distance: match}]");
  try {
    run(text, dir);
    FAIL("the run went through");
  } catch (const sfx::DataError& e) {
    const std::string what = e.what();
    CHECK_THAT(what, Catch::Contains("every descriptor failed on every model (12 failures"));
    CHECK_THAT(what, Catch::Contains("the first: "));
    CHECK_THAT(what, !Catch::Contains("none of the 0 models"));
  }
}

TEST_CASE("models with the same file name in different folders keep their own diagram files", "[pipeline]") {
  const sfx::testing::TempDir dir_scratch("pipeline-same-names");
  const fs::path dir = dir_scratch.path();
  fs::create_directories(dir / "round");
  fs::create_directories(dir / "long");
  sfx::write_mesh(sfx::testing::icosphere(3), (dir / "round" / "m.off").string());
  sfx::write_mesh(sfx::testing::uv_sphere(24, 12, 2.0), (dir / "round" / "n.off").string());
  sfx::write_mesh(sfx::testing::capsule(0.3, 2.0), (dir / "long" / "m.off").string());
  sfx::write_mesh(sfx::testing::capsule(0.25, 2.5), (dir / "long" / "n.off").string());
  std::ofstream((dir / "classes.csv").string()) << "file,class\nround/m.off,round\nround/n.off,round\n"
                                                   "long/m.off,long\nlong/n.off,long\n";
  const std::string text =
      "sfx: 1\nname: t\ndataset: {root: " + dir.string() +
      ", classes: classes.csv}\n"
      "mappings: {f1: barycenter-distance}\nmeasurings: {area: area}\ndistances: {match: matching}\n"
      "descriptors: [{mapping: f1, measuring: area, distance: match}]\n"
      "output: {dir: " +
      (dir / "out").string() + ", report: false, diagrams: true}\n";
  const auto r = run(text, dir);
  REQUIRE(r.result.exit_code == 0);
  const fs::path diagrams = dir / "out" / "diagrams" / "f1__area__match";
  for (const char* stem : {"round__m", "round__n", "long__m", "long__n"})
    CHECK(fs::exists(diagrams / (std::string(stem) + ".txt")));
  // Each file holds its own model's size function.
  const auto& d = descriptor(r.result, "f1/area/match");
  for (std::size_t k = 0; k < d.models.size(); ++k) {
    std::string name = r.result.dataset.models[d.models[k]].name;
    name.replace(name.find('/'), 1, "__");
    name.resize(name.size() - 4);  // ".off"
    CHECK(sfx::testing::read_bytes((diagrams / (name + ".txt")).string()) == sfx::to_diagram_text(d.size_functions[k]));
  }
}

TEST_CASE("a sweep whose test set would have no class of two models is refused before any work", "[pipeline]") {
  const sfx::testing::TempDir dir_scratch("pipeline-sweep-sizes");
  const fs::path dir = dir_scratch.path();
  small_classes(dir);  // four models per class
  const std::string text =
      edited(experiment_text(dir), "training: {per_class: 2, seed: 3}", "training: {per_class: 3, seed: 3}");
  CHECK_THROWS_WITH(run(text, dir),
                    Catch::Contains("exp.yaml:12:") &&
                        Catch::Contains("the test set (3 models left after training) has no class with two models"));
  CHECK_FALSE(fs::exists(dir / "out" / "diagrams"));  // nothing was computed
}

namespace {

std::string slurp_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// The fused matrix recomputed here from the members' matrices, independently of fusion.cpp:
// rank = mean rank of each entry in its row (ties share it) over n - 1, symmetrised.
std::vector<double> expected_rank_fusion(const std::vector<const sfx::DistanceMatrix*>& members) {
  const std::size_t n = members.front()->count;
  std::vector<double> sum(n * n, 0.0);
  for (const auto* m : members) {
    std::vector<double> r(n * n, 0.0);
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        if (a == b) continue;
        double below = 0, equal = 0;  // entries of row a (other than a itself) below / equal to d(a, b)
        for (std::size_t c = 0; c < n; ++c)
          if (c != a) below += (*m)(a, c) < (*m)(a, b), equal += (*m)(a, c) == (*m)(a, b);
        r[a * n + b] = (below + (equal + 1) / 2) / static_cast<double>(n - 1);
      }
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b)
        if (a != b) sum[a * n + b] += 0.5 * (r[a * n + b] + r[b * n + a]) / static_cast<double>(members.size());
  }
  return sum;
}

}  // namespace

TEST_CASE(
    "fusion: a fused matrix is the mean of its members' symmetrised per-query ranks, evaluated like any descriptor",
    "[pipeline][fusion]") {
  const sfx::testing::TempDir dir_scratch("pipeline-fusion");
  const fs::path dir = dir_scratch.path();
  small_classes(dir);
  const std::string text =
      edited(experiment_text(dir), "fusion: {top2: {members: {top: 2}, normalize: mean, weights: learned}}",
             "fusion:\n  pair: {members: [f1/area/match, \"f3/*/match\"], normalize: rank}\n"
             "  everything: {members: all, normalize: zscore, weights: learned}");
  auto r = run(text, dir);
  REQUIRE(r.result.exit_code == 0);
  REQUIRE(r.result.fusions.size() == 2);
  const auto& pair = r.result.fusions[0];
  CHECK(pair.id == "pair");
  CHECK(pair.members == std::vector<std::string>{"f1/area/match", "f3/area/match", "f3/rmin/match"});
  CHECK(pair.weights == std::vector<double>(3, 1.0 / 3));
  const auto& fused = descriptor(r.result, "pair");
  std::vector<const sfx::DistanceMatrix*> members;
  for (const auto& id : pair.members) {
    members.push_back(&descriptor(r.result, id).matrix);
    REQUIRE(descriptor(r.result, id).models == fused.models);  // every model has every member
  }
  const auto want = expected_rank_fusion(members);
  REQUIRE(fused.matrix.values.size() == want.size());
  for (std::size_t e = 0; e < want.size(); ++e) CHECK(fused.matrix.values[e] == Approx(want[e]).margin(1e-12));
  // Evaluated like any descriptor: metrics.csv, queries.csv, the matrices, results.json's fusions.
  CHECK(slurp_file((dir / "out" / "metrics.csv").string()).find("\npair,,,,12,") != std::string::npos);
  CHECK(fs::exists(dir / "out" / "matrices" / "pair.bin"));
  CHECK(fs::exists(dir / "out" / "fusion.csv"));
  CHECK(!fs::exists(dir / "out" / "diagrams" / "pair"));
  REQUIRE(r.json["fusions"].size() == 2);
  CHECK(r.json["fusions"][1]["members"].size() == 4);
  CHECK(r.json["fusions"][1]["test"]["queries"].get<int>() > 0);
  double total = 0;
  for (double w : r.result.fusions[1].weights) total += w;
  CHECK(total == Approx(1.0));
  // Changing only the fusion section recomputes no size function.
  auto again = run(edited(text, "normalize: zscore", "normalize: mean"), dir);
  CHECK(again.result.computed == 0);
  CHECK(again.result.fusions[1].normalize == "mean");
}

TEST_CASE("sweep.distance takes a list: the ranking is over mapping x measuring x distance", "[pipeline][fusion]") {
  const sfx::testing::TempDir dir_scratch("pipeline-sweep-distances");
  const fs::path dir = dir_scratch.path();
  small_classes(dir);
  std::string text = edited(experiment_text(dir), "distances:\n  match: matching\n",
                            "distances:\n  match: matching\n  w1: {plugin: wasserstein, params: {p: 1}}\n");
  text = edited(text, "distance: match,", "distance: [match, w1],");
  auto r = run(text, dir);
  REQUIRE(r.result.exit_code == 0);
  CHECK(r.result.sweep.ranking.size() == 8);
  std::set<std::string> distances;
  for (const auto& e : r.result.sweep.ranking) distances.insert(e.descriptor.substr(e.descriptor.rfind('/') + 1));
  CHECK(distances == std::set<std::string>{"match", "w1"});
  CHECK(r.result.computed == 12 * 4);  // size functions do not depend on the distance: computed once
}
