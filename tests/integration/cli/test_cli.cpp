// The `sfx` executable as a user meets it: exit codes, one-line errors, plugin listing.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <boost/filesystem.hpp>
#include <nlohmann/json.hpp>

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

Result sfx(const std::string& args) {
  static int counter = 0;
  const fs::path dir = fs::temp_directory_path() / ("sfx-cli-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::create_directories(dir);
  const std::string cmd = std::string(SFX_EXECUTABLE) + " " + args + " > " + (dir / "out").string() + " 2> " +
                          (dir / "err").string() + " < /dev/null";
  const int raw = std::system(cmd.c_str());
  Result r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir / "out"), slurp(dir / "err")};
  fs::remove_all(dir);
  return r;
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("sfx-cli-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(p.string()) << text;
  return p;
}

}  // namespace

using Catch::Matchers::Contains;

TEST_CASE("sfx --version names the plugin API and ABI", "[cli]") {
  auto r = sfx("--version");
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Contains("plugin API"));
  CHECK_THAT(r.out, Contains("boost-"));
}

TEST_CASE("sfx plugins --json lists every built-in plugin with its full schema", "[cli]") {
  auto r = sfx("plugins --json");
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

  auto only = sfx("plugins --kind distance --json");
  REQUIRE(only.status == 0);
  CHECK(nlohmann::json::parse(only.out).size() == 3);
  CHECK(sfx("plugins --kind colour").status == 2);
}

TEST_CASE("usage errors exit 2 with one clear line", "[cli]") {
  auto r = sfx("frobnicate");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("unknown command 'frobnicate'"));
  CHECK(sfx("").status == 2);
  auto missing = sfx("run");
  CHECK(missing.status == 2);
  CHECK_THAT(missing.err, Contains("missing EXPERIMENT.yaml"));
  auto badopt = sfx("run x.yaml --bogus");
  CHECK(badopt.status == 2);
  CHECK_THAT(badopt.err, Contains("bogus"));
  CHECK(sfx("help run").status == 0);
  CHECK(sfx("help nothing").status == 2);
}

TEST_CASE("configuration errors name file:line:column and exit 2", "[cli]") {
  auto nofile = sfx("run /nonexistent/experiment.yaml");
  CHECK(nofile.status == 2);
  CHECK_THAT(nofile.err, Contains("/nonexistent/experiment.yaml: cannot open"));

  const auto p = write("typo.yaml",
                       "sfx: 1\ndataset: {root: /tmp, classes: c.csv}\nmappings:\n  f1: barycenter-distanse\n"
                       "measurings: {a: area}\ndistances: {m: matching}\ndescriptors: [{mapping: f1, measuring: a, distance: m}]\n");
  auto r = sfx("run " + p.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains(p.string() + ":4:7: unknown mapping plugin 'barycenter-distanse'; did you mean barycenter-distance?"));
  // One line, no stack dump.
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);

  const auto q = write("param.yaml",
                       "sfx: 1\ndataset: {root: /tmp, classes: c.csv}\nmappings:\n  f3: {plugin: integral-geodesic, params: {samples: 0}}\n"
                       "measurings: {a: area}\ndistances: {m: matching}\ndescriptors: [{mapping: f3, measuring: a, distance: m}]\n");
  auto rq = sfx("run " + q.string());
  CHECK(rq.status == 2);
  CHECK_THAT(rq.err, Contains(q.string() + ":4:"));
  CHECK_THAT(rq.err, Contains("parameter 'samples': expected a value in [1, 4096], found 0"));
  fs::remove(p);
  fs::remove(q);
}

TEST_CASE("a missing class file is a clear run error", "[cli]") {
  const auto p = write("noclasses.yaml",
                       "sfx: 1\ndataset: {root: /nonexistent, classes: c.csv}\nmappings: {f1: barycenter-distance}\n"
                       "measurings: {a: area}\ndistances: {m: matching}\ndescriptors: [{mapping: f1, measuring: a, distance: m}]\n"
                       "output: {dir: /tmp/sfx-cli-noclasses}\n");
  auto r = sfx("run --quiet " + p.string());
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Contains("/nonexistent/c.csv: class file not found"));
  fs::remove(p);
}

TEST_CASE("sfx skeleton writes the embedded graph and the coloured regions of a real mesh", "[cli]") {
  const fs::path prefix = fs::temp_directory_path() / ("sfx-cli-skel-" + std::to_string(::getpid()));
  auto r = sfx("skeleton " + std::string(SFX_DATASET_DIR) + "/meshes/21.off.gz --mapping barycenter-distance --levels 10 --out " +
               prefix.string());
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("1 cycles"));  // a cup: genus 1
  const std::string obj = slurp(prefix.string() + ".graph.obj");
  const std::string ply = slurp(prefix.string() + ".regions.ply");
  CHECK_THAT(obj, Contains("\nv "));
  CHECK_THAT(obj, Contains("\nl "));
  CHECK_THAT(ply, Contains("ply"));
  CHECK_THAT(ply, Contains("red"));
  auto bad = sfx("skeleton " + std::string(SFX_DATASET_DIR) + "/meshes/21.off.gz --mapping integral-geodesic --param samples=x --out " +
                 prefix.string());
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Contains("parameter 'samples': expected int, found 'x'"));
  fs::remove(prefix.string() + ".graph.obj");
  fs::remove(prefix.string() + ".regions.ply");
}
