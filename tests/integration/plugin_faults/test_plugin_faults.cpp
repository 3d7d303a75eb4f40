// Faulty plugins loaded from real plugin files by the real `sfx run`: each fault is reported with
// the plugin and the model, the run finishes for everything else (exit 3) with exactly the
// results of a healthy run, and --strict stops at the first fault (exit 1).
//
// Six models, two classes, distinct vertex counts; each faulty plugin misbehaves on one model
// only (its `on_vertices` parameter), so every failure has exactly one expected (plugin, model).
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <boost/filesystem.hpp>
#include <nlohmann/json.hpp>

#include <sfx/mesh/mesh_io.hpp>

#include "support/shapes.hpp"

namespace fs = boost::filesystem;

namespace {

struct Result {
  int status;
  std::string out, err;
  double seconds;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p.string(), std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `sfx run` with SFX_PLUGIN_PATH at the fault fixtures (the built-in plugins come from the
// folder next to the executable).
Result sfx_run(const fs::path& dir, const std::string& args) {
  const std::string cmd = "SFX_PLUGIN_PATH=" + std::string(SFX_FAULT_PLUGIN_DIR) + " " + SFX_EXECUTABLE + " run " +
                          args + " > " + (dir / "stdout").string() + " 2> " + (dir / "stderr").string() +
                          " < /dev/null";
  const auto t0 = std::chrono::steady_clock::now();
  const int raw = std::system(cmd.c_str());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir / "stdout"), slurp(dir / "stderr"), s};
}

// Latitude/longitude spheres squashed ("round", a flat spheroid) or stretched ("long") along z,
// so that no mapping is constant on them;
// vertex count slices * (stacks - 1) + 2, different for every model.
struct ModelSpec {
  const char* name;
  int slices, stacks;
  double stretch;
  int vertices;
};
const ModelSpec kModels[] = {{"round-a", 8, 5, 0.6, 34}, {"round-b", 9, 5, 0.6, 38}, {"round-c", 10, 5, 0.6, 42},
                             {"long-a", 8, 7, 2.0, 50},  {"long-b", 9, 7, 2.0, 56},  {"long-c", 11, 7, 2.0, 68}};

fs::path make_dataset(const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("sfx-plugin-faults-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "data");
  std::ofstream csv((dir / "data" / "classes.csv").string());
  csv << "file,class\n";
  for (const auto& m : kModels) {
    sfx::TriangleMesh mesh = sfx::testing::uv_sphere(m.slices, m.stacks);
    for (auto& v : mesh.vertices) v.z *= m.stretch;
    REQUIRE(static_cast<int>(mesh.vertex_count()) == m.vertices);
    sfx::write_mesh(mesh, (dir / "data" / (std::string(m.name) + ".off")).string());
    csv << m.name << ".off," << (m.stretch < 1.0 ? "round" : "long") << "\n";
  }
  return dir;
}

// One faulty plugin per instance, each aimed at one model (or at none when `healthy`).
struct Fault {
  const char* instance;
  const char* kind;  // "mapping" or "measuring"
  const char* plugin;
  const char* model;
  int vertices;
};
const Fault kFaults[] = {
    {"fthrow", "mapping", "fault-throw", "round-a", 34},   {"fint", "mapping", "fault-throw-int", "round-b", 38},
    {"fnan", "mapping", "fault-nan", "long-a", 50},        {"fsize", "mapping", "fault-size", "long-b", 56},
    {"mnodes", "measuring", "fault-nodes", "round-c", 42}, {"mnan", "measuring", "fault-nan-measure", "long-c", 68}};

std::string experiment(bool healthy, bool with_faulty = true) {
  auto inst = [&](const Fault& f) {
    return std::string("  ") + f.instance + ": {plugin: " + f.plugin +
           ", params: {on_vertices: " + std::to_string(healthy ? 1 : f.vertices) + "}}\n";
  };
  std::string maps = "mappings:\n  bary: barycenter-distance\n", meas = "measurings:\n  area: area\n";
  if (with_faulty)
    for (const auto& f : kFaults) (std::string(f.kind) == "mapping" ? maps : meas) += inst(f);
  std::string desc = "descriptors:\n  - {mapping: bary, measuring: area, distance: match}\n";
  if (with_faulty)
    desc +=
        "  - {mapping: [fthrow, fint, fnan, fsize], measuring: area, distance: match}\n"
        "  - {mapping: bary, measuring: [mnodes, mnan], distance: match}\n";
  return "sfx: 1\nname: faults\ndataset: {root: data, classes: classes.csv}\nskeleton: {levels: 6}\n" + maps + meas +
         "distances:\n  match: matching\n" + desc + "output: {dir: out, report: false}\n";
}

fs::path write_experiment(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream((dir / name).string()) << text;
  return dir / name;
}

std::string descriptor_of(const Fault& f) {
  return std::string(f.kind) == "mapping" ? std::string(f.instance) + "/area/match"
                                          : std::string("bary/") + f.instance + "/match";
}

// Every diagram file of an output folder, by "<descriptor folder>/<model>".
std::map<std::string, std::string> diagrams(const fs::path& out) {
  std::map<std::string, std::string> d;
  for (fs::recursive_directory_iterator it(out / "diagrams"), end; it != end; ++it)
    if (fs::is_regular_file(it->path()))
      d[it->path().parent_path().filename().string() + "/" + it->path().stem().string()] = slurp(it->path());
  return d;
}

}  // namespace

using Catch::Matchers::Contains;

TEST_CASE("faulty plugins are reported with plugin and model, the rest is computed as without them",
          "[plugin_faults]") {
  const fs::path dir = make_dataset("run");
  const auto faulty = write_experiment(dir, "faulty.yaml", experiment(false));
  const auto healthy = write_experiment(dir, "healthy.yaml", experiment(true));

  const Result r = sfx_run(dir, faulty.string() + " --out " + (dir / "out-faulty").string() + " --quiet -j 2");
  INFO("stderr:\n" << r.err);
  REQUIRE(r.status == 3);  // finished, some models failed
  CHECK_THAT(r.err, !Contains("Segmentation") && !Contains("terminate called"));

  std::ifstream in((dir / "out-faulty" / "results.json").string());
  REQUIRE(in);
  const auto json = nlohmann::json::parse(in);
  REQUIRE(json["failures"].size() == std::size(kFaults));

  // stderr names, for each fault, the model and the plugin on the same line.
  std::vector<std::string> lines;
  for (std::istringstream s(r.err); s;) {
    std::string line;
    std::getline(s, line);
    lines.push_back(line);
  }
  for (const auto& f : kFaults) {
    INFO("fault " << f.plugin << " on " << f.model);
    bool named = false;
    for (const auto& line : lines)
      named |=
          line.find(f.model) != std::string::npos && line.find(std::string("'") + f.plugin + "'") != std::string::npos;
    CHECK(named);
    bool in_json = false;
    for (const auto& j : json["failures"]) {
      const auto model = j["model"].get<std::string>(), message = j["message"].get<std::string>();
      if (model.find(f.model) == std::string::npos) continue;
      in_json = true;
      CHECK(j["stage"] == f.kind);
      // Instance, plugin and (for a measuring function) the mapping under it, each in its field.
      CHECK(j["instance"] == f.instance);
      CHECK(j["plugin"] == f.plugin);
      if (std::string(f.kind) == "measuring")
        CHECK(j["mapping"] == "bary");
      else
        CHECK(j["mapping"].is_null());
      CHECK_THAT(message, Contains(std::string("'") + f.plugin + "'"));
    }
    CHECK(in_json);
  }

  // Each faulty descriptor misses exactly its model; the healthy one has all six.
  std::map<std::string, std::size_t> models;
  for (const auto& d : json["descriptors"]) models[d["id"].get<std::string>()] = d["models"].get<std::size_t>();
  CHECK(models["bary/area/match"] == 6);
  for (const auto& f : kFaults) CHECK(models[descriptor_of(f)] == 5);

  // The same experiment with every plugin healthy: every size function the faulty run computed
  // is identical, byte for byte; the faulty run has exactly the healthy run's files minus one
  // model per faulty plugin.
  const Result h = sfx_run(dir, healthy.string() + " --out " + (dir / "out-healthy").string() + " --quiet -j 2");
  INFO("healthy stderr:\n" << h.err);
  REQUIRE(h.status == 0);
  const auto dh = diagrams(dir / "out-healthy"), df = diagrams(dir / "out-faulty");
  CHECK(dh.size() == 6 * (1 + std::size(kFaults)));
  CHECK(df.size() == dh.size() - std::size(kFaults));
  for (const auto& [key, text] : df) {
    INFO(key);
    REQUIRE(dh.count(key));
    CHECK(text == dh.at(key));
  }
  // The descriptor no plugin fault touches: same matrix and metrics as in a run without the
  // faulty plugins at all.
  const fs::path plain_dir = dir / "plain";
  fs::create_directories(plain_dir / "data");
  for (fs::directory_iterator it(dir / "data"), end; it != end; ++it)
    fs::copy_file(it->path(), plain_dir / "data" / it->path().filename());
  const auto plain = write_experiment(plain_dir, "plain.yaml", experiment(true, false));
  const Result p = sfx_run(plain_dir, plain.string() + " --out " + (plain_dir / "out").string() + " --quiet");
  REQUIRE(p.status == 0);
  std::ifstream pin((plain_dir / "out" / "results.json").string());
  const auto pjson = nlohmann::json::parse(pin);
  CHECK(slurp(plain_dir / "out" / "matrices" / "bary__area__match.txt") ==
        slurp(dir / "out-faulty" / "matrices" / "bary__area__match.txt"));
  for (const auto& d : json["descriptors"])
    if (d["id"] == "bary/area/match") CHECK(d["metrics"] == pjson["descriptors"][0]["metrics"]);
  fs::remove_all(dir);
}

TEST_CASE("a plugin that fails on every model costs its descriptors only, also in a sweep", "[plugin_faults]") {
  // Found by an SDK trial: the run used to stop with "label at least two models alike".
  const fs::path dir = make_dataset("everywhere");
  const auto e = write_experiment(
      dir, "e.yaml",
      "sfx: 1\nname: everywhere\ndataset: {root: data, classes: classes.csv}\nskeleton: {levels: 6}\n"
      "mappings:\n  bary: barycenter-distance\n  fthrow: {plugin: fault-throw, params: {on_vertices: 0}}\n"
      "measurings:\n  area: area\n  radius: radius-avg\ndistances:\n  match: matching\n"
      "sweep: {mappings: all, measurings: all, distance: match}\noutput: {dir: out, report: true}\n");
  const Result r = sfx_run(dir, e.string() + " -j 2");
  INFO("stderr:\n" << r.err);
  CHECK(r.status == 3);
  CHECK_THAT(r.err, Contains("descriptor fthrow/area/match is left out of the results: only 0 of the 6 models have "
                             "its size function"));
  CHECK_THAT(r.err, !Contains("label at least two models alike"));
  std::ifstream in((dir / "out" / "results.json").string());
  REQUIRE(in);
  const auto json = nlohmann::json::parse(in);
  std::vector<std::string> ids, skipped, ranked;
  for (const auto& d : json["descriptors"]) ids.push_back(d["id"]);
  for (const auto& d : json["skipped_descriptors"]) skipped.push_back(d["descriptor"]);
  for (const auto& d : json["sweep"]["ranking"]) ranked.push_back(d["descriptor"]);
  CHECK(ids == std::vector<std::string>{"bary/area/match", "bary/radius/match"});
  CHECK(skipped == std::vector<std::string>{"fthrow/area/match", "fthrow/radius/match"});
  CHECK(ranked.size() == 2);
  CHECK(fs::exists(dir / "out" / "report.html"));
  CHECK_FALSE(fs::exists(dir / "out" / "matrices" / "fthrow__area__match.txt"));

  // Every descriptor failing is the dataset's problem, as before.
  const auto all = write_experiment(
      dir, "all.yaml",
      "sfx: 1\nname: all\ndataset: {root: data, classes: classes.csv}\nskeleton: {levels: 6}\n"
      "mappings:\n  fthrow: {plugin: fault-throw, params: {on_vertices: 0}}\nmeasurings:\n  area: area\n"
      "distances:\n  match: matching\ndescriptors: [{mapping: fthrow, measuring: area, distance: match}]\n"
      "output: {dir: out-all}\n");
  const Result a = sfx_run(dir, all.string() + " --quiet");
  CHECK(a.status == 1);
  CHECK_THAT(a.err, Contains("every descriptor failed on every model (6 failures") &&
                        Contains("refusing this mesh on purpose"));
  fs::remove_all(dir);
}

TEST_CASE("under --strict the first plugin fault stops the run with exit 1", "[plugin_faults]") {
  const fs::path dir = make_dataset("strict");
  const auto faulty = write_experiment(dir, "faulty.yaml", experiment(false));
  const Result r = sfx_run(dir, faulty.string() + " --out " + (dir / "out").string() + " --quiet --strict -j 1");
  INFO("stderr:\n" << r.err);
  CHECK(r.status == 1);
  CHECK(r.seconds < 20);
  bool named = false;
  for (const auto& f : kFaults)
    named |=
        r.err.find(f.model) != std::string::npos && r.err.find(std::string("'") + f.plugin + "'") != std::string::npos;
  CHECK(named);
  CHECK(!fs::exists(dir / "out" / "results.json"));  // nothing written as if it had succeeded
  fs::remove_all(dir);
}

TEST_CASE("a distance plugin returning NaN, a negative value or throwing stops the run, naming it", "[plugin_faults]") {
  for (const char* plugin : {"fault-nan-distance", "fault-negative-distance", "fault-throw-distance"}) {
    INFO(plugin);
    const fs::path dir = make_dataset(std::string("distance-") + plugin);
    const std::string text =
        "sfx: 1\nname: d\ndataset: {root: data, classes: classes.csv}\nskeleton: {levels: 6}\n"
        "mappings:\n  bary: barycenter-distance\nmeasurings:\n  area: area\n"
        "distances:\n  bad: " +
        std::string(plugin) +
        "\n"
        "descriptors:\n  - {mapping: bary, measuring: area, distance: bad}\n"
        "output: {dir: out, report: false}\n";
    const auto file = write_experiment(dir, "d.yaml", text);
    const Result r = sfx_run(dir, file.string() + " --out " + (dir / "out").string() + " --quiet -j 2");
    INFO("stderr:\n" << r.err);
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Contains(std::string("distance plugin '") + plugin + "'"));
    CHECK_THAT(r.err, Contains("bary/area/bad"));
    CHECK(!fs::exists(dir / "out" / "results.json"));
    fs::remove_all(dir);
  }
}

TEST_CASE("a rebuilt plugin library is not served the old build's cached results", "[plugin_faults]") {
  // Same plugin name and version, different bytes (as after editing and rebuilding without
  // raising the version): its descriptors are computed again, the built-in ones stay cached.
  const fs::path dir = make_dataset("rebuilt");
  fs::create_directories(dir / "plugins");
  const fs::path lib = dir / "plugins" / "fault_mappings.so";
  fs::copy_file(fs::path(SFX_FAULT_PLUGIN_DIR) / "fault_mappings.so", lib);
  const fs::path exp = dir / "exp.yaml";
  std::ofstream(exp.string()) << "sfx: 1\nname: rebuilt\nplugin_paths: [plugins]\n"
                                 "dataset: {root: data, classes: classes.csv}\nskeleton: {levels: 6}\n"
                                 "mappings:\n  z: {plugin: fault-throw, params: {on_vertices: 999}}\n"
                                 "  f1: barycenter-distance\n"
                                 "measurings:\n  area: area\ndistances:\n  match: matching\n"
                                 "descriptors: [{mapping: [z, f1], measuring: area, distance: match}]\n"
                                 "output: {dir: out, report: false}\n";
  auto counts = [&] {
    const std::string cmd = "SFX_PLUGIN_PATH= " + std::string(SFX_EXECUTABLE) + " run " + exp.string() + " > " +
                            (dir / "stdout").string() + " 2> " + (dir / "stderr").string() + " < /dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::smatch m;
    const std::string err = slurp(dir / "stderr");
    REQUIRE(std::regex_search(err, m, std::regex("size functions: ([0-9]+) cached, ([0-9]+) computed")));
    return std::make_pair(std::stoi(m[1]), std::stoi(m[2]));
  };
  CHECK(counts() == std::make_pair(0, 12));
  CHECK(counts() == std::make_pair(12, 0));
  std::ofstream(lib.string(), std::ios::app | std::ios::binary) << '\0';  // new bytes, same code
  CHECK(counts() == std::make_pair(6, 6));
  fs::remove_all(dir);
}

TEST_CASE("sfx plugins and sfx skeleton load the folders an experiment would", "[plugin_faults]") {
  // With SFX_PLUGIN_PATH empty, the fixtures are found only through --plugin-path or the
  // experiment's plugin_paths (relative to the experiment's folder, as `sfx run` reads them).
  const fs::path dir = make_dataset("plugin-paths");
  fs::create_directories(dir / "plugins");
  fs::copy_file(fs::path(SFX_FAULT_PLUGIN_DIR) / "fault_mappings.so", dir / "plugins" / "fault_mappings.so");
  const fs::path exp = dir / "exp.yaml";
  std::ofstream(exp.string()) << "sfx: 1\nplugin_paths: [plugins]\ndataset: {root: data, classes: classes.csv}\n"
                                 "mappings: {z: fault-throw}\nmeasurings: {area: area}\ndistances: {match: matching}\n"
                                 "descriptors: [{mapping: z, measuring: area, distance: match}]\n";
  auto sfx = [&](const std::string& args) {
    const std::string cmd = "SFX_PLUGIN_PATH= " + std::string(SFX_EXECUTABLE) + " " + args + " > " +
                            (dir / "stdout").string() + " 2> " + (dir / "stderr").string() + " < /dev/null";
    const int raw = std::system(cmd.c_str());
    return Result{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir / "stdout"), slurp(dir / "stderr"), 0};
  };
  auto names = [](const std::string& json) {
    std::vector<std::string> out;
    for (const auto& p : nlohmann::json::parse(json)) out.push_back(p["name"].get<std::string>());
    return out;
  };
  auto has = [](const std::vector<std::string>& v, const char* name) {
    return std::find(v.begin(), v.end(), name) != v.end();
  };

  const auto plain = sfx("plugins --kind mapping --json");
  REQUIRE(plain.status == 0);
  CHECK_FALSE(has(names(plain.out), "fault-throw"));
  const auto by_folder = sfx("plugins --kind mapping --json --plugin-path " + (dir / "plugins").string());
  REQUIRE(by_folder.status == 0);
  CHECK(has(names(by_folder.out), "fault-throw"));
  CHECK(has(names(by_folder.out), "barycenter-distance"));  // the built-in ones too
  const auto by_experiment = sfx("plugins --kind mapping --json --experiment " + exp.string());
  REQUIRE(by_experiment.status == 0);
  CHECK(has(names(by_experiment.out), "fault-throw"));

  const auto missing = sfx("plugins --plugin-path " + (dir / "nowhere").string());
  CHECK(missing.status == 2);
  CHECK_THAT(missing.err, Contains((dir / "nowhere").string() + "' is not a folder"));

  // sfx skeleton finds the plugin through --plugin-path (fault-throw throws only on on_vertices).
  const fs::path mesh = dir / "data" / "round-a.off";
  REQUIRE(fs::exists(mesh));
  const std::string skeleton =
      "skeleton " + mesh.string() + " --mapping fault-throw --levels 4 --out " + (dir / "sk").string();
  CHECK_THAT(sfx(skeleton).err, Contains("unknown mapping") && Contains("fault-throw"));
  const auto found = sfx(skeleton + " --plugin-path " + (dir / "plugins").string() + " --param on_vertices=1");
  CHECK(found.status == 0);
  CHECK(fs::exists(dir / "sk.graph.obj"));
  fs::remove_all(dir);
}
