// `sfx run` killed with SIGKILL at several points, then run again: nothing is lost or corrupt.
// For each kill point (times spread over a measured uninterrupted run, and "when the cache holds
// N size functions"): the rerun exits 0, reports no corrupt cache entry, reuses at least every
// size function committed before the kill, writes complete outputs, and its results.json equals
// the uninterrupted run's (timings and cache counts removed). A last case kills the same output
// folder several times in a row before finishing it.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <boost/filesystem.hpp>
#include <nlohmann/json.hpp>

#include <sfx/mesh/mesh_io.hpp>

#include "support/shapes.hpp"

namespace fs = boost::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p.string(), std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Size functions committed to the cache, read through a read-only connection (never creates or
// changes the file); -1 while there is no cache yet.
long long committed_size_functions(const fs::path& cache) {
  if (!fs::exists(cache)) return -1;
  sqlite3* db = nullptr;
  long long n = -1;
  if (sqlite3_open_v2(cache.string().c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 2000);
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM entries WHERE kind = 'size-function'", -1, &st, nullptr) ==
            SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      n = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return n;
}

std::string integrity(const fs::path& cache) {
  sqlite3* db = nullptr;
  std::string out = "cannot open";
  if (sqlite3_open_v2(cache.string().c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return out;
}

struct Child {
  pid_t pid;
  fs::path err;
};

Child start(const fs::path& experiment, const fs::path& out, const std::string& tag) {
  const fs::path err = out.parent_path() / (out.filename().string() + "." + tag + ".stderr");
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int e = ::open(err.string().c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int n = ::open("/dev/null", O_RDWR);
    ::dup2(n, 0);
    ::dup2(n, 1);
    ::dup2(e, 2);
    ::execl(SFX_EXECUTABLE, SFX_EXECUTABLE, "run", experiment.c_str(), "--out", out.c_str(), "-j", "2",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return {pid, err};
}

int wait_exit(const Child& c) {
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

struct Finished {
  int status;
  std::string err;
  double seconds;
};

Finished run_to_end(const fs::path& experiment, const fs::path& out, const std::string& tag) {
  const auto t0 = Clock::now();
  const Child c = start(experiment, out, tag);
  const int status = wait_exit(c);
  return {status, slurp(c.err), since(t0)};
}

// Kills the run after `seconds`, or as soon as the cache holds `entries` size functions
// (entries > 0). Returns false if the run ended by itself first.
bool run_and_kill(const fs::path& experiment, const fs::path& out, double seconds, long long entries,
                  const std::string& tag) {
  const Child c = start(experiment, out, tag);
  const auto t0 = Clock::now();
  for (;;) {
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) == c.pid) return false;
    const bool due = entries > 0 ? committed_size_functions(out / "cache.sqlite") >= entries : since(t0) >= seconds;
    if (due) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(entries > 0 ? 2 : 5));
    if (since(t0) > 120) break;  // never hang the suite
  }
  ::kill(c.pid, SIGKILL);
  wait_exit(c);
  return true;
}

// Outputs of a finished run are complete: results.json parses, every CSV has a header and
// rows with the header's number of fields.
void check_outputs(const fs::path& out) {
  const auto json = nlohmann::json::parse(slurp(out / "results.json"));  // throws if truncated
  CHECK(json.contains("descriptors"));
  for (const char* name : {"metrics.csv", "per_class.csv"}) {
    INFO(name);
    const std::string text = slurp(out / name);
    REQUIRE(!text.empty());
    CHECK(text.back() == '\n');
    std::istringstream lines(text);
    std::string header, line;
    std::getline(lines, header);
    const auto fields = std::count(header.begin(), header.end(), ',');
    std::size_t rows = 0;
    while (std::getline(lines, line)) {
      CHECK(std::count(line.begin(), line.end(), ',') == fields);
      ++rows;
    }
    CHECK(rows > 0);
  }
  // Binary matrices: "SFXDM001", u64 n, n² doubles, nothing more or less.
  std::size_t matrices = 0;
  for (fs::directory_iterator it(out / "matrices"), end; it != end; ++it) {
    if (it->path().extension() != ".bin") continue;
    INFO(it->path().string());
    const std::string bin = slurp(it->path());
    REQUIRE(bin.size() >= 16);
    CHECK(bin.compare(0, 8, "SFXDM001") == 0);
    std::uint64_t n = 0;
    for (int b = 0; b < 8; ++b) n |= std::uint64_t(static_cast<unsigned char>(bin[8 + b])) << (8 * b);
    CHECK(bin.size() == 16 + 8 * n * n);
    ++matrices;
  }
  CHECK(matrices == 8);  // one per descriptor
  // No half-written `<file>.tmp.<pid>` of a killed run survives a finished rerun.
  std::size_t temporaries = 0;
  for (fs::recursive_directory_iterator it(out), end; it != end; ++it)
    if (it->path().filename().string().find(".tmp.") != std::string::npos) {
      INFO("left behind: " << it->path().string());
      ++temporaries;
    }
  CHECK(temporaries == 0);
}

nlohmann::json comparable(const fs::path& out) {
  auto j = nlohmann::json::parse(slurp(out / "results.json"));
  j.erase("timings");
  j.erase("cache");
  return j;
}

// "sfx: size functions: N cached, M computed"
std::pair<long long, long long> cache_line(const std::string& err) {
  std::smatch m;
  if (!std::regex_search(err, m, std::regex("size functions: ([0-9]+) cached, ([0-9]+) computed"))) return {-1, -1};
  return {std::stoll(m[1]), std::stoll(m[2])};
}

// Eight closed meshes in four classes, fine enough that a run takes a few seconds.
fs::path make_dataset() {
  const fs::path dir = fs::temp_directory_path() / ("sfx-interrupt-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "data");
  std::ofstream csv((dir / "data" / "classes.csv").string());
  csv << "file,class\n";
  auto add = [&](const std::string& name, const std::string& klass, sfx::TriangleMesh mesh) {
    sfx::write_mesh(mesh, (dir / "data" / (name + ".off")).string());
    csv << name << ".off," << klass << "\n";
  };
  for (int k = 0; k < 2; ++k) {
    add("ball" + std::to_string(k), "ball", sfx::testing::uv_sphere(64 + 4 * k, 40));
    sfx::TriangleMesh egg = sfx::testing::uv_sphere(64 + 4 * k, 42);
    for (auto& v : egg.vertices) v.z *= 1.8;
    add("egg" + std::to_string(k), "egg", egg);
    add("ring" + std::to_string(k), "ring", sfx::testing::torus(1.0, 0.3 + 0.05 * k, 80, 32));
    add("pill" + std::to_string(k), "pill", sfx::testing::capsule(0.4, 1.2 + 0.3 * k, 48, 12, 24));
  }
  std::ofstream((dir / "exp.yaml").string())
      << "sfx: 1\nname: interrupt\ndataset: {root: data, classes: classes.csv}\nskeleton: {levels: 12}\n"
         "mappings:\n  f1: barycenter-distance\n  f3: {plugin: integral-geodesic, params: {samples: 1024, geodesic: "
         "dijkstra}}\n"
         "measurings: {area: area, rmin: radius-min, rmax: radius-max, value: mapping-value}\n"
         "distances: {match: matching}\n"
         "descriptors:\n  - {mapping: all, measuring: all, distance: match}\n"
         "output: {dir: out, report: true}\n";
  return dir;
}

}  // namespace

TEST_CASE("sfx run killed at any point and rerun loses nothing", "[interrupt]") {
  const fs::path dir = make_dataset();
  const fs::path exp = dir / "exp.yaml";

  const Finished ref = run_to_end(exp, dir / "reference", "run");
  INFO("reference stderr:\n" << ref.err);
  REQUIRE(ref.status == 0);
  const long long total = committed_size_functions(dir / "reference" / "cache.sqlite");
  REQUIRE(total == 8 * 8);
  REQUIRE(cache_line(ref.err) == std::make_pair(0LL, total));
  const auto reference = comparable(dir / "reference");
  WARN("uninterrupted run: " << ref.seconds << " s");

  struct Point {
    double seconds;
    long long entries;
  };
  std::vector<Point> points;
  for (double s : {0.2, 0.5, 1.0, 2.0})
    if (s < 0.9 * ref.seconds) points.push_back({s, 0});
  for (double f : {0.3, 0.9}) points.push_back({f * ref.seconds, 0});
  points.push_back({0, 1});
  points.push_back({0, total / 2});

  int k = 0, partial = 0;  // kills that left some but not all size functions committed
  for (const Point& p : points) {
    const fs::path out = dir / ("out" + std::to_string(k++));
    INFO("kill after " << p.seconds << " s / at " << p.entries << " cached size functions, in " << out);
    const bool killed = run_and_kill(exp, out, p.seconds, p.entries, "killed");
    const long long before = std::max(0LL, committed_size_functions(out / "cache.sqlite"));
    partial += killed && before > 0 && before < total;
    if (fs::exists(out / "cache.sqlite")) CHECK(integrity(out / "cache.sqlite") == "ok");
    // Whatever the kill left is whole: outputs are renamed into place, never written in place.
    if (fs::exists(out / "results.json")) CHECK_NOTHROW(nlohmann::json::parse(slurp(out / "results.json")));

    const Finished re = run_to_end(exp, out, "rerun");
    INFO("killed: " << killed << ", size functions committed before the rerun: " << before << "\nrerun stderr:\n"
                    << re.err);
    REQUIRE(re.status == 0);
    CHECK(re.err.find("corrupt") == std::string::npos);
    const auto [cached, computed] = cache_line(re.err);
    CHECK(cached >= before);
    CHECK(cached + computed == total);
    check_outputs(out);
    CHECK(comparable(out) == reference);
  }

  // The points must really interrupt work in progress, or the test proves nothing.
  CHECK(partial >= 2);

  {  // several kills of the same folder, then a full run
    const fs::path out = dir / "repeated";
    long long last = 0;
    for (double s : {0.1, 0.3, 0.3, 0.3}) {
      run_and_kill(exp, out, s * ref.seconds, 0, "killed");
      const long long now = std::max(0LL, committed_size_functions(out / "cache.sqlite"));
      CHECK(now >= last);  // a kill never removes what an earlier run committed
      last = now;
    }
    const Finished re = run_to_end(exp, out, "rerun");
    INFO("rerun stderr:\n" << re.err);
    REQUIRE(re.status == 0);
    CHECK(re.err.find("corrupt") == std::string::npos);
    CHECK(cache_line(re.err).first >= last);
    check_outputs(out);
    CHECK(comparable(out) == reference);
  }
  fs::remove_all(dir);
}
