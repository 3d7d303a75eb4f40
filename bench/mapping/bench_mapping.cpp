// Benchmark: each mapping function (f1..f4, loaded as plugins) on a sample of the SHREC 2007
// watertight meshes, beside the time to load + validate + normalize the same mesh in the same run.
//
//   bench_mapping [--quick] [--meshes N] [--dataset DIR] [--reps R]
//                 [--samples K] [--scale R] [--threshold T] [--geodesic heat|exact|dijkstra] [--quality]
//
// Targets (brief): f1, f2 <= 2x load+validate; f3 <= 0.3 s on a 20k-face mesh, one core.
// Times are process CPU time (everything here runs on one thread; CPU time is what "one core"
// means and does not count the waiting when other jobs share the machine), best of --reps runs.
// --quality also compares f3 with K samples against f3 with 256 samples (max |difference|).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sfx/core/registry.hpp>
#include <sfx/error.hpp>
#include <sfx/geodesic/features.hpp>
#include <sfx/geodesic/geodesic.hpp>
#include <sfx/mesh/mesh_io.hpp>

namespace {

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Entry {
  std::string file, cls;
  std::size_t faces = 0;
};

std::vector<Entry> read_stats(const std::string& dir) {
  std::ifstream in(dir + "/stats.csv");
  if (!in) throw sfx::DataError(dir + "/stats.csv: cannot open (pass --dataset DIR)");
  std::string line;
  std::getline(in, line);  // header: file,class,vertices,faces,...
  std::vector<Entry> out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (cells.size() < 4) continue;
    out.push_back({cells[0], cells[1], static_cast<std::size_t>(std::stoul(cells[3]))});
  }
  return out;
}

template <class F>
double best_seconds(int reps, F&& f) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const double t0 = cpu_seconds();
    f();
    best = std::min(best, cpu_seconds() - t0);
  }
  return best;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) try {
  bool quick = false, quality = false;
  std::size_t mesh_count = 20;
  int reps = 3;
  std::string dataset = SFX_BENCH_DATASET_DIR;
  sfx::Params f3_over, f4_over;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw sfx::ConfigError("bench_mapping: " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--quick")
      quick = true;
    else if (a == "--quality")
      quality = true;
    else if (a == "--meshes")
      mesh_count = std::stoul(value());
    else if (a == "--reps")
      reps = std::max(1, std::stoi(value()));
    else if (a == "--dataset")
      dataset = value();
    else if (a == "--samples")
      f3_over.set("samples", std::int64_t{std::stoll(value())});
    else if (a == "--scale")
      f4_over.set("scale", std::stod(value()));
    else if (a == "--threshold")
      f4_over.set("threshold", std::stod(value()));
    else if (a == "--geodesic") {  // f3 and f4 alike
      const std::string method = value();
      f3_over.set("geodesic", method);
      f4_over.set("geodesic", method);
    } else
      throw sfx::ConfigError("bench_mapping: unknown option '" + a + "'");
  }
  if (quick) {
    mesh_count = 2;
    reps = 1;
  }

  sfx::PluginRegistry registry;
  for (const std::string& file : split(SFX_BENCH_PLUGIN_FILES, '|')) registry.load_library(file);
  const std::vector<std::string> names{"barycenter-distance", "bounding-sphere-distance", "integral-geodesic",
                                       "curvature-geodesic"};
  std::vector<std::unique_ptr<sfx::MappingFunction>> maps;
  for (const std::string& name : names) {
    const sfx::RegisteredPlugin& p = registry.get(sfx::PluginKind::mapping, name);
    sfx::Params params = sfx::default_params(p.descriptor.params);
    const sfx::Params& over = name == "integral-geodesic"    ? f3_over
                              : name == "curvature-geodesic" ? f4_over
                                                             : sfx::Params{};
    for (const auto& [k, v] : over.values()) params.set(k, v);
    std::cout << name << ": " << (params.canonical().empty() ? "(no parameters)" : params.canonical()) << "\n";
    maps.push_back(sfx::make_mapping(p, params));
  }

  // The sample: evenly spaced over the dataset, plus the mesh closest to 20k faces (f3 target).
  const std::vector<Entry> all = read_stats(dataset);
  std::vector<std::size_t> pick;
  std::size_t twenty_k = 0;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (std::abs(double(all[i].faces) - 20000) < std::abs(double(all[twenty_k].faces) - 20000)) twenty_k = i;
  pick.push_back(twenty_k);
  if (quick) {
    std::size_t small = 0;  // and the mesh closest to 5k faces
    for (std::size_t i = 0; i < all.size(); ++i)
      if (std::abs(double(all[i].faces) - 5000) < std::abs(double(all[small].faces) - 5000)) small = i;
    pick.push_back(small);
  } else {
    for (std::size_t j = 0; j + 1 < mesh_count && j < all.size(); ++j) {
      const std::size_t i = (j * all.size()) / (mesh_count - 1 > 0 ? mesh_count - 1 : 1);
      if (i != twenty_k && i < all.size()) pick.push_back(i);
    }
  }

  std::printf("\n%-14s %-12s %7s %9s | %9s %6s | %9s %6s | %9s %6s | %9s %6s %5s\n", "mesh", "class", "faces",
              "load ms", "f1 ms", "x", "f2 ms", "x", "f3 ms", "x", "f4 ms", "x", "tips");
  std::vector<double> r1, r2, r3, r4, ms3, ms4;
  double f3_at_20k = 0;
  for (std::size_t i : pick) {
    const Entry& e = all[i];
    const std::string path = dataset + "/" + e.file;
    sfx::TriangleMesh mesh;
    const double t_load = best_seconds(reps, [&] { mesh = sfx::load_mesh(path); });
    double t[4];
    sfx::ScalarField f;
    for (int m = 0; m < 4; ++m)
      t[m] = best_seconds(m < 2 ? reps : std::min(reps, 2), [&] { f = maps[m]->evaluate(mesh); });
    std::size_t tips = 0;
    for (double x : f.values) tips += x == 0.0;  // f4 is exactly 0 at its feature points
    const std::string label = e.file.substr(e.file.find('/') + 1);
    std::printf("%-14s %-12s %7zu %9.1f | %9.2f %6.2f | %9.2f %6.2f | %9.1f %6.1f | %9.1f %6.1f %5zu\n", label.c_str(),
                e.cls.c_str(), mesh.face_count(), 1e3 * t_load, 1e3 * t[0], t[0] / t_load, 1e3 * t[1], t[1] / t_load,
                1e3 * t[2], t[2] / t_load, 1e3 * t[3], t[3] / t_load, tips);
    r1.push_back(t[0] / t_load);
    r2.push_back(t[1] / t_load);
    r3.push_back(t[2] / t_load);
    r4.push_back(t[3] / t_load);
    ms3.push_back(1e3 * t[2]);
    ms4.push_back(1e3 * t[3]);
    if (i == twenty_k) f3_at_20k = t[2];
  }
  std::printf("\nmedian ratio to load+validate: f1 %.2f  f2 %.2f  f3 %.1f  f4 %.1f\n", median(r1), median(r2),
              median(r3), median(r4));
  std::printf(
      "target f1, f2 <= 2x load+validate: %s (worst f1 %.2f, f2 %.2f)\n",
      *std::max_element(r1.begin(), r1.end()) <= 2 && *std::max_element(r2.begin(), r2.end()) <= 2 ? "met" : "MISSED",
      *std::max_element(r1.begin(), r1.end()), *std::max_element(r2.begin(), r2.end()));
  std::printf("target f3 <= 0.3 s on a 20k-face mesh (%s, %zu faces): %.3f s, %s\n", all[twenty_k].file.c_str(),
              all[twenty_k].faces, f3_at_20k, f3_at_20k <= 0.3 ? "met" : "MISSED");

  std::printf(
      "summary: mapping f3 / f4 CPU ms per model, median of %zu meshes | %.1f / %.1f (%.1fx / %.1fx load) |  | \n",
      pick.size(), median(ms3), median(ms4), median(r3), median(r4));
  std::printf("summary: mapping f3 on a 20k-face mesh (%s) | %.3f s | <= 0.3 s | %s\n", all[twenty_k].file.c_str(),
              f3_at_20k, f3_at_20k <= 0.3 ? "met" : "MISSED");

  if (quality) {
    std::printf("\nf3 quality: max |f3(K) - f3(256)| (f3 in [0, 1]) and time\n%-14s", "mesh");
    const std::vector<std::size_t> ks{16, 32, 48, 64, 128};
    for (std::size_t k : ks) std::printf(" %8zu %7s", k, "ms");
    std::printf("\n");
    for (std::size_t i : pick) {
      const sfx::TriangleMesh mesh = sfx::load_mesh(dataset + "/" + all[i].file);
      const sfx::ScalarField ref = sfx::integral_geodesic_distance(mesh, 256);
      std::printf("%-14s", all[i].file.substr(all[i].file.find('/') + 1).c_str());
      for (std::size_t k : ks) {
        sfx::ScalarField f;
        const double t = best_seconds(1, [&] { f = sfx::integral_geodesic_distance(mesh, k); });
        double worst = 0;
        for (std::size_t v = 0; v < f.size(); ++v) worst = std::max(worst, std::abs(f[v] - ref[v]));
        std::printf(" %8.4f %7.1f", worst, 1e3 * t);
      }
      std::printf("\n");
    }
  }
  return 0;
} catch (const std::exception& e) {
  std::cerr << "bench_mapping: " << e.what() << "\n";
  return 1;
}
