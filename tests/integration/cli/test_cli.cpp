// The `sfx` executable as a user meets it: exit codes, one-line errors, plugin listing.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <boost/filesystem.hpp>
#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "support/temp_dir.hpp"

namespace fs = boost::filesystem;

namespace {

struct Result {
  int status;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs sfx with `args` (in folder `cwd` if given) and collects its exit status and output.
Result run_sfx(const std::string& args, const std::string& cwd = "") {
  const sfx::testing::TempDir dir("cli-run");
  const std::string cmd = (cwd.empty() ? "" : "cd '" + cwd + "' && ") + std::string(SFX_EXECUTABLE) + " " + args +
                          " > " + dir.file("out") + " 2> " + dir.file("err") + " < /dev/null";
  const int raw = std::system(cmd.c_str());
  return Result{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir.file("out")), slurp(dir.file("err"))};
}

}  // namespace

using Catch::Matchers::Contains;

TEST_CASE("sfx --version names the plugin API and ABI", "[cli]") {
  auto r = run_sfx("--version");
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Contains("plugin API"));
  CHECK_THAT(r.out, Contains("boost-"));
}

TEST_CASE("sfx plugins --json lists every built-in plugin with its full schema", "[cli]") {
  auto r = run_sfx("plugins --json");
  REQUIRE(r.status == 0);
  auto j = nlohmann::json::parse(r.out);
  std::map<std::string, std::string> kinds;
  for (const auto& p : j) {
    kinds[p["name"]] = p["kind"];
    CHECK_FALSE(p["summary"].get<std::string>().empty());
    CHECK_FALSE(p["version"].get<std::string>().empty());
    CHECK_THAT(p["library"].get<std::string>(), Contains(p["name"].get<std::string>() + ".so"));
    for (const auto& s : p["params"]) {
      CHECK(s.contains("type"));
      CHECK(s.contains("default"));
      CHECK_FALSE(s["doc"].get<std::string>().empty());
    }
  }
  for (const char* m : {"barycenter-distance", "bounding-sphere-distance", "integral-geodesic", "curvature-geodesic"})
    CHECK(kinds[m] == "mapping");
  for (const char* m : {"area", "radius-min", "radius-max", "radius-avg", "boundary-up-length", "boundary-down-length",
                        "cone-up-area", "cone-down-area", "bbox-pair-1", "bbox-pair-2", "bbox-pair-3", "mapping-value"})
    CHECK(kinds[m] == "measuring");
  for (const char* m : {"matching", "hausdorff", "wasserstein"}) CHECK(kinds[m] == "distance");

  auto only = run_sfx("plugins --kind distance --json");
  REQUIRE(only.status == 0);
  CHECK(nlohmann::json::parse(only.out).size() == 3);
  CHECK(run_sfx("plugins --kind colour").status == 2);
  // An unbounded side is shown open: inf itself is not a value a real parameter takes.
  CHECK_THAT(run_sfx("plugins --kind distance").out, Contains("internal_p (real, default 0, range [0, inf)): "));
}

TEST_CASE("usage errors exit 2 with one clear line", "[cli]") {
  auto r = run_sfx("frobnicate");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("unknown command 'frobnicate'"));
  CHECK(run_sfx("").status == 2);
  auto missing = run_sfx("run");
  CHECK(missing.status == 2);
  CHECK_THAT(missing.err, Contains("missing EXPERIMENT.yaml"));
  auto badopt = run_sfx("run x.yaml --bogus");
  CHECK(badopt.status == 2);
  CHECK_THAT(badopt.err, Contains("bogus"));
  CHECK(run_sfx("help run").status == 0);
  CHECK(run_sfx("help nothing").status == 2);
}

TEST_CASE("configuration errors name file:line:column and exit 2", "[cli]") {
  const sfx::testing::TempDir dir("cli");
  auto write = [&](const std::string& name, const std::string& text) { return fs::path(dir.write(name, text)); };
  auto nofile = run_sfx("run /nonexistent/experiment.yaml");
  CHECK(nofile.status == 2);
  CHECK_THAT(nofile.err, Contains("/nonexistent/experiment.yaml: cannot open"));

  const auto p = write(
      "typo.yaml",
      "sfx: 1\ndataset: {root: /tmp, classes: c.csv}\nmappings:\n  f1: barycenter-distanse\n"
      "measurings: {a: area}\ndistances: {m: matching}\ndescriptors: [{mapping: f1, measuring: a, distance: m}]\n");
  auto r = run_sfx("run " + p.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains(p.string() +
                             ":4:7: unknown mapping plugin 'barycenter-distanse'; did you mean barycenter-distance?"));
  // One line, no stack dump.
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);

  const auto q = write(
      "param.yaml",
      "sfx: 1\ndataset: {root: /tmp, classes: c.csv}\nmappings:\n  f3: {plugin: integral-geodesic, params: {samples: "
      "0}}\n"
      "measurings: {a: area}\ndistances: {m: matching}\ndescriptors: [{mapping: f3, measuring: a, distance: m}]\n");
  auto rq = run_sfx("run " + q.string());
  CHECK(rq.status == 2);
  CHECK_THAT(rq.err, Contains(q.string() + ":4:"));
  CHECK_THAT(rq.err, Contains("parameter 'samples': expected a value in [1, 4096], found 0"));
}

TEST_CASE("a missing class file is a clear run error", "[cli]") {
  const sfx::testing::TempDir dir("cli");
  const std::string p =
      dir.write("noclasses.yaml",
                "sfx: 1\ndataset: {root: /nonexistent, classes: c.csv}\nmappings: {f1: barycenter-distance}\n"
                "measurings: {a: area}\ndistances: {m: matching}\ndescriptors: [{mapping: f1, measuring: a, "
                "distance: m}]\noutput: {dir: " +
                    dir.file("out") + "}\n");
  auto r = run_sfx("run --quiet " + p);
  CHECK(r.status == 2);  // a configuration error
  CHECK_THAT(r.err, Contains("/nonexistent: dataset folder not found (dataset.root"));
  const std::string q =
      dir.write("noclasses2.yaml",
                "sfx: 1\ndataset: {root: " + dir.path() +
                    ", classes: c.csv}\nmappings: {f1: barycenter-distance}\n"
                    "measurings: {a: area}\ndistances: {m: matching}\ndescriptors: [{mapping: f1, measuring: a, "
                    "distance: m}]\noutput: {dir: " +
                    dir.file("out") + "}\n");
  r = run_sfx("run --quiet " + q);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("/c.csv: class file not found (dataset.classes"));
}

namespace {

// A regular octahedron scaled by (1, 1, s): four small closed meshes in two classes.
std::string octahedron(double s) {
  std::ostringstream o;
  o << "OFF\n6 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 " << s << "\n0 0 " << -s << "\n"
    << "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";
  return o.str();
}

// An experiment over four such meshes (f1 x area), written into `dir`; returns its path.
std::string small_experiment(const sfx::testing::TempDir& dir, const std::string& extra = "") {
  dir.write("a1.off", octahedron(1.0));
  dir.write("a2.off", octahedron(1.1));
  dir.write("b1.off", octahedron(2.0));
  dir.write("b2.off", octahedron(2.2));
  dir.write("c.csv", "file,class\na1.off,a\na2.off,a\nb1.off,b\nb2.off,b\n");
  return dir.write("e.yaml", "sfx: 1\ndataset: {root: " + dir.path() + ", classes: c.csv" + extra +
                                 "}\nmappings: {f1: barycenter-distance}\nmeasurings: {a: area}\n"
                                 "distances: {m: matching}\ndescriptors: [{mapping: f1, measuring: a, distance: m}]\n"
                                 "output: {dir: " +
                                 dir.file("out") + "}\n");
}

}  // namespace

TEST_CASE("absurd numbers on the command line are refused or tamed, and every command has --help", "[cli]") {
  const sfx::testing::TempDir dir("cli-numbers");
  const std::string e = small_experiment(dir);
  // More threads than cores count as all cores (TBB crashed at -j 70000).
  auto many = run_sfx("run --quiet -j 100000 " + e);
  CHECK(many.status == 0);
  CHECK_THAT(many.err, !Contains("TBB Warning"));
  auto negative = run_sfx("synth --out " + dir.file("syn") + " --per-class -1");  // wrapped to 2^64 - 1 before
  CHECK(negative.status == 2);
  CHECK_THAT(negative.err, Contains("--per-class -1 is out of range; use 1 to 1000"));
  auto few = run_sfx("synth --out " + dir.file("syn") + " --faces 10");
  CHECK(few.status == 2);
  CHECK_THAT(few.err, Contains("target_faces = 10 is out of range; use 1000 to 1000000"));
  for (const char* command : {"run", "synth", "skeleton", "preprocess", "diagram", "plugins"}) {
    auto help = run_sfx(std::string(command) + " --help");
    CHECK(help.status == 0);
    CHECK_THAT(help.out, Contains(std::string("usage: sfx ") + command));
  }
}

TEST_CASE(
    "an output folder that is a file, a damaged cache, every model failing: clear and not fatal when it need not be",
    "[cli]") {
  const sfx::testing::TempDir dir("cli-outputs");
  const std::string e = small_experiment(dir);
  auto onfile = run_sfx("run --quiet --out " + e + " " + e);
  CHECK(onfile.status == 2);
  CHECK_THAT(onfile.err, Contains(e + ": the output folder is an existing file; choose another output.dir (or --out)"));

  REQUIRE(run_sfx("run --quiet " + e).status == 0);
  {  // damage the cache's pages past the header: reads see corrupt pages, writes fail
    const fs::path cache = dir.file("out") + "/cache.sqlite";
    std::fstream f(cache.string(), std::ios::in | std::ios::out | std::ios::binary);
    const auto size = static_cast<std::streamoff>(fs::file_size(cache));
    for (std::streamoff off = 4096; off < size; off += 997) {
      f.seekg(off);
      const char c = static_cast<char>(f.get() ^ 0x5a);
      f.seekp(off);
      f.put(c);
    }
  }
  fs::remove_all(dir.file("out") + "/diagrams");
  auto damaged = run_sfx("run --quiet " + e);
  CHECK(damaged.status == 0);
  CHECK_THAT(damaged.err, Contains("this run goes on without storing in the cache"));
  CHECK(fs::exists(dir.file("out") + "/results.json"));

  const sfx::testing::TempDir bad("cli-all-fail");
  const std::string b = small_experiment(bad, ", max_faces: 4");  // every octahedron has 8
  auto all = run_sfx("run --quiet " + b);
  CHECK(all.status == 1);
  CHECK_THAT(all.err, Contains("every one of the 4 models failed to load (each is listed above)"));
  CHECK_THAT(all.err, Contains("the limit of 4 triangles (dataset.max_faces in an experiment)"));
  CHECK_THAT(all.err, !Contains("label at least two models alike"));

  // Every model loaded but no two share a class: the labels are the problem, not a descriptor.
  const sfx::testing::TempDir lone("cli-lone-classes");
  const std::string l = small_experiment(lone);
  lone.write("c.csv", "file,class\na1.off,a\na2.off,b\nb1.off,c\nb2.off,d\n");
  auto alone = run_sfx("run --quiet " + l);
  CHECK(alone.status == 1);
  CHECK_THAT(alone.err, Contains("label at least two models alike") && !Contains("is left out"));
}

TEST_CASE("a training model that is not in the dataset is a configuration error, found before any work", "[cli]") {
  const sfx::testing::TempDir dir("cli-training");
  const std::string e = small_experiment(dir);
  std::ofstream(e, std::ios::app) << "sweep: {mappings: all, measurings: all, distance: m,\n"
                                     "        training: {models: [a1.off, b7.off]}}\n";
  auto r = run_sfx("run --quiet " + e);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("e.yaml:8:8: sweep.training.models: 'b7.off' is not a model of the dataset") &&
                        Contains("(e.g. a1.off, a2.off, b1.off)"));
  CHECK_FALSE(fs::exists(dir.file("out") + "/results.json"));
}

TEST_CASE("the plugin loader's warnings are shown also when the experiment is then refused", "[cli]") {
  const sfx::testing::TempDir dir("cli-loader-warnings");
  fs::create_directories(dir.file("plugins"));
  dir.write("plugins/broken.so", "not a shared library");
  const std::string e = small_experiment(dir);
  std::string text = slurp(e);
  text.replace(text.find("measurings: {a: area}"), 21, "measurings: {a: {plugin: area, params: {scale: 2}}}");
  std::ofstream(e) << "plugin_paths: [" << dir.file("plugins") << "]\n" << text;
  auto r = run_sfx("run --quiet " + e);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("sfx: warning: ") && Contains("broken.so"));
  CHECK_THAT(r.err, Contains("has no parameter 'scale'"));
}

TEST_CASE("scores and the training sample do not depend on the order of the class file", "[cli]") {
  // Eight octahedra: after normalization every size function is the same, so every distance ties.
  // Expected over the orders of tied models, NN is R / N = 3/7 for every query; ties broken by
  // index would favour the class listed first. The training sample is drawn by name and class name.
  const sfx::testing::TempDir dir("cli-order");
  std::string forward = "file,class\n", backward;
  for (const char* c : {"a", "b"})
    for (int k = 1; k <= 4; ++k) {
      const std::string name = std::string(c) + std::to_string(k) + ".off";
      dir.write(name, octahedron(1.0));
      forward += name + "," + c + "\n";
      backward = name + "," + c + "\n" + backward;
    }
  dir.write("forward.csv", forward);
  dir.write("backward.csv", "file,class\n" + backward);
  nlohmann::json results[2];
  for (int i = 0; i < 2; ++i) {
    const std::string e =
        dir.write("e" + std::to_string(i) + ".yaml",
                  "sfx: 1\ndataset: {root: " + dir.path() + ", classes: " + (i ? "backward.csv" : "forward.csv") +
                      "}\nmappings: {f1: barycenter-distance}\nmeasurings: {a: area, r: radius-avg}\n"
                      "distances: {m: matching}\nsweep: {mappings: all, measurings: all, distance: m, "
                      "training: {per_class: 2, seed: 5}}\noutput: {dir: " +
                      dir.file("out" + std::to_string(i)) + ", report: false}\n");
    auto r = run_sfx("run --quiet " + e);
    REQUIRE(r.status == 0);
    // The eight files are byte-identical: said, also under --quiet, and listed.
    CHECK_THAT(r.err, Contains("sfx: warning: 8 models have identical files (a1.off, a2.off"));
    std::ifstream in(dir.file("out" + std::to_string(i)) + "/results.json");
    results[i] = nlohmann::json::parse(in);
    CHECK(results[i]["dataset"]["identical_models"].size() == 1);
    CHECK(results[i]["dataset"]["identical_models"][0].size() == 8);
  }
  for (int i = 0; i < 2; ++i)
    for (const auto& d : results[i]["descriptors"]) CHECK(d["metrics"]["nn"].get<double>() == Approx(3.0 / 7));
  auto names = [](const nlohmann::json& j) {
    std::vector<std::string> v;
    for (const auto& m : j["sweep"]["training_models"]) v.push_back(m.get<std::string>());
    std::sort(v.begin(), v.end());
    return v;
  };
  CHECK(names(results[0]) == names(results[1]));
  CHECK(results[0]["descriptors"][0]["metrics"]["pr_area"] == results[1]["descriptors"][0]["metrics"]["pr_area"]);
  // Each plugin instance names the library file that computed it, in full, and that library's version.
  REQUIRE(results[0]["plugins"].size() == 4);
  for (const auto& p : results[0]["plugins"]) {
    const std::string path = p["library_path"].get<std::string>();
    CHECK(fs::path(path).is_absolute());
    CHECK(fs::exists(path));
    CHECK(fs::path(path).filename().string() == p["library"].get<std::string>());
    CHECK_FALSE(p["library_version"].get<std::string>().empty());
  }
}

namespace {

// `per_class` octahedra of growing size in each class (a1.off, a2.off, ...; the same k in two
// classes gives byte-identical files), and their class-file rows (no header).
std::string write_octahedra(const sfx::testing::TempDir& dir, std::initializer_list<const char*> classes,
                            int per_class) {
  std::string rows;
  for (const char* c : classes)
    for (int k = 1; k <= per_class; ++k) {
      const std::string name = std::string(c) + std::to_string(k) + ".off";
      dir.write(name, octahedron(1.0 + 0.1 * k));
      rows += name + "," + c + "\n";
    }
  return rows;
}

}  // namespace

TEST_CASE("a class's training sample does not depend on the other classes", "[cli]") {
  // Each class draws from its own generator (seed, class name): adding a class, or losing one to
  // failures, leaves the other classes' samples as they were.
  const sfx::testing::TempDir dir("cli-draws");
  const std::string two = "file,class\n" + write_octahedra(dir, {"a", "b"}, 6);
  const std::string three = write_octahedra(dir, {"0"}, 6);  // the added class sorts first
  dir.write("two.csv", two);
  dir.write("three.csv", two + three);
  std::vector<std::string> samples[2];
  for (int i = 0; i < 2; ++i) {
    const std::string e =
        dir.write("e" + std::to_string(i) + ".yaml",
                  "sfx: 1\ndataset: {root: " + dir.path() + ", classes: " + (i ? "three.csv" : "two.csv") +
                      "}\nmappings: {f1: barycenter-distance}\nmeasurings: {a: area}\ndistances: {m: matching}\n"
                      "sweep: {mappings: all, measurings: all, distance: m, training: {per_class: 3, seed: 11}}\n"
                      "output: {dir: " +
                      dir.file("out" + std::to_string(i)) + ", report: false}\n");
    auto r = run_sfx("run --quiet " + e);
    REQUIRE(r.status == 0);
    std::ifstream in(dir.file("out" + std::to_string(i)) + "/results.json");
    const nlohmann::json results = nlohmann::json::parse(in);
    for (const auto& m : results["sweep"]["training_models"]) {
      const std::string name = m.get<std::string>();
      if (name[0] != '0') samples[i].push_back(name);
    }
    std::sort(samples[i].begin(), samples[i].end());
  }
  CHECK(samples[0].size() == 6);
  CHECK(samples[0] == samples[1]);
}

TEST_CASE("a sweep reports only its top_k on the test set", "[cli]") {
  const sfx::testing::TempDir dir("cli-topk");
  const std::string csv = "file,class\n" + write_octahedra(dir, {"a", "b"}, 4);
  dir.write("classes.csv", csv);
  const std::string e =
      dir.write("e.yaml", "sfx: 1\ndataset: {root: " + dir.path() +
                              ", classes: classes.csv}\n"
                              "mappings: {f1: barycenter-distance}\n"
                              "measurings: {a: area, r: radius-avg, m: radius-max}\n"
                              "distances: {m: matching}\nsweep: {mappings: all, measurings: all, "
                              "distance: m, training: {per_class: 2}, top_k: 2}\n"
                              "fusion: {top2: {members: {top: 2}, weights: learned}}\noutput: {dir: " +
                              dir.file("out") + "}\n");
  REQUIRE(run_sfx("run --quiet " + e).status == 0);
  std::ifstream in(dir.file("out") + "/results.json");
  const nlohmann::json results = nlohmann::json::parse(in);
  const auto& ranking = results["sweep"]["ranking"];
  REQUIRE(ranking.size() == 3);
  CHECK(ranking[0]["test"]["queries"] == 4);
  CHECK(ranking[1]["test"]["queries"] == 4);
  CHECK(ranking[2]["test"].is_null());
  CHECK(ranking[2]["training"]["queries"] == 4);
  CHECK(results["sweep"]["held_out"] == true);  // 4 and 4: equal sizes, still a held-out split
  // The fused descriptor's training scores (which chose its weights) and test scores are reported.
  REQUIRE(results["fusions"].size() == 1);
  CHECK(results["fusions"][0]["id"] == "top2");
  CHECK(results["fusions"][0]["members"].size() == 2);
  CHECK(results["fusions"][0]["training"]["queries"] == 4);
  CHECK(results["fusions"][0]["test"]["queries"] == 4);
  CHECK(results["fusions"][0]["weights_chosen"].is_string());
  CHECK_THAT(slurp(dir.file("out") + "/fusion.csv"), Contains("\ntop2,2,rank,"));
  const std::string csv_out = slurp(dir.file("out") + "/sweep.csv");
  CHECK_THAT(csv_out, Contains("\n3," + ranking[2]["descriptor"].get<std::string>() + ","));
  CHECK_THAT(csv_out, Contains(",,,,,,,\n"));
  const std::string html = slurp(dir.file("out") + "/report.html");
  CHECK(html.find("no training set was given") == std::string::npos);
  // queries.csv: one row per descriptor and query; its means are metrics.csv's scores.
  std::istringstream rows(slurp(dir.file("out") + "/queries.csv"));
  std::string line;
  std::getline(rows, line);
  CHECK(line == "descriptor,model,class,nn,ft,st,e,dcg,pr_area,average_rank,last_place");
  std::map<std::string, std::pair<double, int>> sums;
  std::set<std::string> models;
  while (std::getline(rows, line)) {
    std::vector<std::string> cells;
    std::stringstream cs(line);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    REQUIRE(cells.size() == 11);
    sums[cells[0]].first += std::stod(cells[8]);
    ++sums[cells[0]].second;
    models.insert(cells[1]);
  }
  CHECK(models.size() == 8);
  REQUIRE(sums.size() == 4);  // three descriptors and the fusion
  for (const auto& d : results["descriptors"]) {
    const auto& [sum, count] = sums[d["id"].get<std::string>()];
    CHECK(count == 8);
    CHECK(sum / count == Approx(d["metrics"]["pr_area"].get<double>()).epsilon(1e-5));
  }
  // A fusion of the top 2 when the sweep ranks one: said, not silently skipped.
  std::string one = slurp(e);
  one.replace(one.find("measurings: {a: area, r: radius-avg, m: radius-max}"), 51, "measurings: {q: radius-min}");
  const std::string e1 = dir.write("one.yaml", one);
  const auto single = run_sfx("run " + e1);
  CHECK(single.status == 0);
  CHECK_THAT(single.err, Contains("fusion 'top2' has 1 evaluated member(s); a fusion needs two or more"));
  // A new measuring function on the same mapping and models: the fields come from the cache, counted.
  CHECK(std::regex_search(single.err, std::regex("mapping fields: [1-8] cached, 0 computed")));
}

TEST_CASE("robustness covers the named descriptors only, and a variant without copies has no scores", "[cli]") {
  const sfx::testing::TempDir dir("cli-robust");
  const std::string csv = "file,class\n" + write_octahedra(dir, {"a", "b"}, 3);
  dir.write("classes.csv", csv);
  // Two descriptors share (f1, area); only the matching one is named. The soup copies are not
  // repaired, so every one of them fails validation.
  const std::string e =
      dir.write("e.yaml", "sfx: 1\ndataset: {root: " + dir.path() +
                              ", classes: classes.csv}\n"
                              "mappings: {f1: barycenter-distance}\nmeasurings: {area: area}\n"
                              "distances: {match: matching, haus: hausdorff}\n"
                              "descriptors: [{mapping: f1, measuring: area, distance: [match, haus]}]\n"
                              "robustness:\n  descriptors: [f1/area/match]\n  variants:\n"
                              "    jitter: {degrade: [{noise: {amplitude: 1.0e-7}}]}\n"
                              "    soup: {degrade: [{flip-faces: {fraction: 0.5}}, to-soup]}\n"
                              "output: {dir: " +
                              dir.file("out") + "}\n");
  const auto r = run_sfx("run --quiet " + e);
  CHECK(r.status == 3);  // the soup copies failed
  std::ifstream in(dir.file("out") + "/results.json");
  const nlohmann::json results = nlohmann::json::parse(in);
  const auto& entries = results["robustness"]["entries"];
  REQUIRE(entries.size() == 2);
  for (const auto& entry : entries) CHECK(entry["descriptor"] == "f1/area/match");
  const auto& jitter = entries[0]["variant"] == "jitter" ? entries[0] : entries[1];
  const auto& soup = entries[0]["variant"] == "soup" ? entries[0] : entries[1];
  CHECK(jitter["queries"] == 6);
  CHECK(jitter["identified"].is_number());
  CHECK(soup["queries"] == 0);
  CHECK(soup["identified"].is_null());
  CHECK(soup["clean"].is_null());
  CHECK_THAT(slurp(dir.file("out") + "/robustness.csv"), Contains("\nsoup,f1/area/match,0,,,,"));
}

TEST_CASE("contradictory training and class lists are refused before any work", "[cli]") {
  const sfx::testing::TempDir dir("cli-lists");
  const std::string csv = "file,class\n" + write_octahedra(dir, {"a", "b"}, 3);
  dir.write("x1.off", octahedron(2.0));
  dir.write("classes.csv", csv + "x1.off,\n");
  auto run = [&](const std::string& dataset_extra, const std::string& training) {
    const std::string e =
        dir.write("e.yaml", "sfx: 1\ndataset: {root: " + dir.path() + ", classes: classes.csv" + dataset_extra +
                                "}\nmappings: {f1: barycenter-distance}\n"
                                "measurings: {a: area}\ndistances: {m: matching}\n"
                                "sweep: {mappings: all, measurings: all, distance: m, training: " +
                                training + "}\noutput: {dir: " + dir.file("out") + "}\n");
    return run_sfx("run --quiet " + e);
  };
  const auto twice = run("", "{models: [a1.off, b1.off, a1.off, b2.off]}");
  CHECK(twice.status == 2);
  CHECK_THAT(twice.err, Contains("e.yaml:6:") && Contains("lists 'a1.off' twice (entries 1 and 3)"));
  const auto distractor = run("", "{models: [a1.off, a2.off, x1.off]}");
  CHECK(distractor.status == 2);
  CHECK_THAT(distractor.err, Contains("'x1.off' is a distractor (it has no class), so it cannot be a training query"));
  const auto both = run(", include_classes: [a, b], distractors: {classes: [b]}", "{per_class: 1}");
  CHECK(both.status == 2);
  CHECK_THAT(both.err, Contains("class 'b' is in dataset.distractors.classes and also in dataset.include_classes"));
  std::ofstream(dir.file("classes.csv")) << csv << "a1.off,a\n";
  const auto dup = run("", "{per_class: 1}");
  CHECK(dup.status == 2);  // the class file is configuration
  CHECK_THAT(dup.err, Contains("classes.csv:8: model 'a1.off' (class 'a') is listed twice"));
  CHECK_FALSE(fs::exists(dir.file("out") + "/results.json"));
}

TEST_CASE("sfx skeleton writes the embedded graph and the coloured regions of a real mesh", "[cli]") {
  const sfx::testing::TempDir dir("cli-skeleton");
  const fs::path prefix = dir.file("skel");
  auto r = run_sfx("skeleton " + std::string(SFX_DATASET_DIR) +
                   "/meshes/21.off.gz --mapping barycenter-distance --levels 10 --out " + prefix.string());
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("1 cycles"));  // a cup: genus 1
  const std::string obj = slurp(prefix.string() + ".graph.obj");
  const std::string ply = slurp(prefix.string() + ".regions.ply");
  CHECK_THAT(obj, Contains("\nv "));
  CHECK_THAT(obj, Contains("\nl "));
  CHECK_THAT(ply, Contains("ply"));
  CHECK_THAT(ply, Contains("red"));
  auto bad = run_sfx("skeleton " + std::string(SFX_DATASET_DIR) +
                     "/meshes/21.off.gz --mapping integral-geodesic --param samples=x --out " + prefix.string());
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Contains("parameter 'samples': expected integer, found 'x'"));
  auto twice = run_sfx("skeleton " + std::string(SFX_DATASET_DIR) +
                       "/meshes/21.off.gz --mapping integral-geodesic --param samples=3 --param samples=40 --out " +
                       prefix.string());
  CHECK(twice.status == 2);
  CHECK_THAT(twice.err, Contains("parameter 'samples' is given twice ('3', then '40')"));
  auto levels = run_sfx("skeleton " + std::string(SFX_DATASET_DIR) +
                        "/meshes/21.off.gz --mapping barycenter-distance --levels 1000000 --out " + prefix.string());
  CHECK(levels.status == 2);
  CHECK_THAT(levels.err, Contains("--levels 1000000 is out of range: give 1 to 10000"));
  // A mesh with a hole: the error names the step that fixes it, as sfx run does.
  const std::string open = dir.write("open.off", "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n");
  auto hole = run_sfx("skeleton " + open + " --mapping barycenter-distance --out " + prefix.string());
  CHECK(hole.status == 1);
  CHECK_THAT(hole.err, Contains("boundary edges") && Contains("preprocessing could fix this") &&
                           Contains("--preprocess") && Contains("fill-holes"));
  // The output folder is made, as sfx run makes its own.
  auto nested = run_sfx("skeleton " + std::string(SFX_DATASET_DIR) +
                        "/meshes/21.off.gz --mapping barycenter-distance --levels 4 --out " + dir.file("new/sub/skel"));
  CHECK(nested.status == 0);
  CHECK(fs::exists(dir.file("new/sub/skel.graph.obj")));
}

TEST_CASE("commands refuse stray arguments and a negative seed", "[cli]") {
  const sfx::testing::TempDir dir("cli-stray");
  auto synth = run_sfx("synth --out " + dir.file("s") + " extra --per-class 1");
  CHECK(synth.status == 2);
  CHECK_THAT(synth.err, Contains("too many positional options"));
  CHECK_FALSE(fs::exists(dir.file("s")));
  CHECK(run_sfx("plugins extra").status == 2);
  auto help = run_sfx("help run extra");
  CHECK(help.status == 2);
  CHECK_THAT(help.err, Contains("'extra' is extra"));
  auto steps = run_sfx("help preprocess-steps");
  CHECK(steps.status == 0);
  CHECK_THAT(steps.out, Contains("min_radius (real, default 0.01, range [0, 1])"));
  auto seed = run_sfx("synth --out " + dir.file("s") + " --seed -1 --per-class 1");
  CHECK(seed.status == 2);
  CHECK_THAT(seed.err, Contains("--seed '-1' is not a seed"));
  auto empty_out = run_sfx("run " + std::string(SFX_SOURCE_DIR) + "/configs/demo.yaml --out ''");
  CHECK(empty_out.status == 2);
  CHECK_THAT(empty_out.err, Contains("--out needs a folder"));
}

TEST_CASE("sfx diagram shows a size function and converts between text and the binary forms", "[cli]") {
  const sfx::testing::TempDir dir("cli-diagram");
  // 1/3 and 0.1 have no exact binary32 value: the compact form rounds them.
  const std::string text =
      dir.write("d.txt", "# a size function\n0.1 0.3333333333333333\n0.1 0.3333333333333333\n0.5 2\n0 inf\n");
  auto shown = run_sfx("diagram " + text);
  REQUIRE(shown.status == 0);
  CHECK(shown.out == "0.1 0.3333333333333333\n0.1 0.3333333333333333\n0.5 2\n0 inf\n");

  REQUIRE(run_sfx("diagram " + text + " --to exact --out " + dir.file("d.sfxd")).status == 0);
  REQUIRE(run_sfx("diagram " + text + " --to compact --out " + dir.file("c.sfxd")).status == 0);
  CHECK(sfx::testing::read_bytes(dir.file("d.sfxd")).size() == 20 + 2 * 20 + 12);
  CHECK(sfx::testing::read_bytes(dir.file("c.sfxd")).size() == 14 + 2 * 9 + 5);
  CHECK(run_sfx("diagram " + dir.file("d.sfxd")).out == shown.out);  // exact: the same text back
  auto compact = run_sfx("diagram " + dir.file("c.sfxd"));
  CHECK(compact.status == 0);
  CHECK(compact.out ==
        "0.10000000149011612 0.3333333432674408\n0.10000000149011612 0.3333333432674408\n0.5 2\n0 inf\n");

  auto info = run_sfx("diagram " + dir.file("c.sfxd") + " --info");
  CHECK(info.status == 0);
  CHECK_THAT(info.out, Contains("binary, version 2 (compact, binary32)") && Contains("3 cornerpoints (2 distinct)") &&
                           Contains("1 cornerlines") && Contains("72 bytes exact") && Contains("37 bytes compact"));

  // Errors: one line each, naming the file, exit 1 for bad data and 2 for bad usage.
  std::string bytes = sfx::testing::read_bytes(dir.file("d.sfxd"));
  bytes[20] = static_cast<char>(bytes[20] ^ 1);
  const std::string flipped = dir.write("flipped.sfxd", bytes);
  auto bad = run_sfx("diagram " + flipped);
  CHECK(bad.status == 1);
  CHECK_THAT(bad.err, Contains(flipped + ": size function descriptor: checksum mismatch"));
  auto empty = run_sfx("diagram " + dir.write("empty.txt", ""));
  CHECK(empty.status == 1);
  CHECK_THAT(empty.err, Contains("empty.txt: empty file"));
  auto badline = run_sfx("diagram " + dir.write("bad.txt", "1 2\n3 x\n"));
  CHECK(badline.status == 1);
  CHECK_THAT(badline.err, Contains("bad.txt:2: 'x' is not a number"));
  auto folder = run_sfx("diagram " + dir.path());
  CHECK(folder.status == 1);
  CHECK_THAT(folder.err, Contains(dir.path() + ": is a folder"));
  // Relative output names (no folder part) are written in the working folder.
  REQUIRE(run_sfx("diagram d.txt --to compact --out rel.sfxd", dir.path()).status == 0);
  REQUIRE(run_sfx("diagram rel.sfxd --out ./rel.txt", dir.path()).status == 0);
  CHECK(sfx::testing::read_bytes(dir.file("rel.txt")) == compact.out);
  CHECK(run_sfx("diagram " + text + " --info --to compact").status == 2);
  CHECK(run_sfx("diagram " + text + " --to compact").status == 2);  // binary needs --out
  CHECK(run_sfx("diagram " + text + " --to zip --out x").status == 2);
  CHECK(run_sfx("help diagram").status == 0);
}

namespace {

// Runs of white space as one space: program_options wraps long descriptions.
std::string collapsed(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool space = c == ' ' || c == '\n' || c == '\t';
    if (space && (out.empty() || out.back() == ' ')) continue;
    out += space ? ' ' : c;
  }
  return out;
}

}  // namespace

TEST_CASE("every command's help is generated from its options: each option and operand is shown with its doc",
          "[cli]") {
  namespace po = boost::program_options;
  const auto overview = run_sfx("help");
  REQUIRE(overview.status == 0);
  REQUIRE(sfx::cli::commands().size() >= 6);
  for (const auto& c : sfx::cli::commands()) {
    INFO("sfx " << c.name);
    const std::string usage = sfx::cli::usage_line(c, 11);
    CHECK_THAT(overview.out, Contains(c.summary));
    CHECK_THAT(collapsed(overview.out), Contains(collapsed(usage)));
    const auto help = run_sfx("help " + c.name);
    REQUIRE(help.status == 0);
    CHECK(help.out == sfx::cli::command_help(c));
    CHECK(help.out.rfind("usage: sfx " + usage + "\n", 0) == 0);
    CHECK(run_sfx(c.name + " --help").out == help.out);
    CHECK(run_sfx(c.name + " -h").out == help.out);
    const std::string flat = collapsed(help.out);
    for (const auto& o : c.operands) {
      CHECK_THAT(usage, Contains(o.metavar));
      CHECK_THAT(flat, Contains(o.metavar + " " + o.doc));
    }
    const po::options_description options = c.options();
    REQUIRE_FALSE(options.options().empty());
    for (const auto& d : options.options()) {
      const std::string name = "--" + d->long_name();
      INFO(name);
      const std::string written = d->canonical_display_name(po::command_line_style::allow_dash_for_short);
      CHECK_THAT(usage, Contains(written.size() == 2 && written[0] == '-' ? written : name));
      CHECK_THAT(flat, Contains(name));
      CHECK_THAT(flat, Contains(collapsed(d->description())));
      if (d->semantic()->max_tokens() > 0) {  // the value's name, as the usage line shows it
        const std::string value = d->format_parameter();
        CHECK_THAT(usage, Contains(value.substr(0, value.find(' '))));
      }
    }
  }
  CHECK_THAT(run_sfx("help skeleton").out, Contains("--levels N (=15)"));
  CHECK_THAT(run_sfx("help run").out, Contains("usage: sfx run EXPERIMENT.yaml [-j N] [--out DIR] [--quiet]"));
}
