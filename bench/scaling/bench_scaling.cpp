// bench_scaling: how each stage grows with the mesh and the distance matrix with the collection.
//
//   bench_scaling [--quick] [--dataset DIR] [--sizes 10000,100000,1000000] [--models 50,100,...]
//
// Meshes: for each target face count, the SHREC 2007 watertight mesh and number k of midpoint
// subdivisions (each splits a triangle into four, so the surface is unchanged) whose face count
// F * 4^k is nearest to the target (fewest subdivisions on ties). Per size: load+validate (the
// mesh is written to a temporary OFF file and read back through sfx::load_mesh, which validates,
// repairs and normalizes), f1 (barycenter-distance), f3 (integral-geodesic, 48 heat-method
// sources), G^f of f3 (15 levels), one measuring function (radius-avg) and the size function.
// Times are wall-clock seconds of one run (single thread), throughput in faces per second.
// Matrix: real diagrams (f1 / radius-avg of meshes spread over the dataset) replicated to N
// models, full N x N matching-distance matrix on 2 threads.
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <sfx/mesh/mesh_io.hpp>
#include <sfx/persistence/distances.hpp>

#include "bench_support.hpp"

namespace {

// Midpoint subdivision: each edge gets its midpoint, each triangle becomes four with the same
// orientation.
sfx::TriangleMesh subdivide(const sfx::TriangleMesh& in) {
  sfx::TriangleMesh out;
  out.vertices = in.vertices;
  out.triangles.reserve(4 * in.triangles.size());
  std::map<std::pair<sfx::VertexId, sfx::VertexId>, sfx::VertexId> mid;
  auto midpoint = [&](sfx::VertexId a, sfx::VertexId b) {
    const auto key = std::minmax(a, b);
    const auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    const auto id = static_cast<sfx::VertexId>(out.vertices.size());
    out.vertices.push_back((in.vertices[a] + in.vertices[b]) * 0.5);
    mid.emplace(key, id);
    return id;
  };
  for (const sfx::Triangle& t : in.triangles) {
    const sfx::VertexId ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({ab, t[1], bc});
    out.triangles.push_back({ca, bc, t[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

std::vector<std::size_t> parse_list(const std::string& s) {
  std::vector<std::size_t> out;
  for (const std::string& item : bench::split(s, ',')) out.push_back(std::stoul(item));
  if (out.empty()) throw sfx::ConfigError("bench_scaling: empty list '" + s + "'");
  return out;
}

template <class F>
double timed(F&& f) {
  const double t0 = bench::wall_seconds();
  f();
  return bench::wall_seconds() - t0;
}

}  // namespace

int main(int argc, char** argv) try {
  bool quick = false;
  std::string dataset = SFX_BENCH_DATASET_DIR;
  std::vector<std::size_t> sizes{10000, 100000, 1000000}, models{50, 100, 200, 400, 800};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw sfx::ConfigError("bench_scaling: " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--quick")
      quick = true;
    else if (a == "--dataset")
      dataset = value();
    else if (a == "--sizes")
      sizes = parse_list(value());
    else if (a == "--models")
      models = parse_list(value());
    else
      throw sfx::ConfigError("bench_scaling: unknown option '" + a +
                             "' (usage: bench_scaling [--quick] [--dataset DIR] [--sizes N,N,..] [--models N,N,..])");
  }
  if (quick) {
    sizes = {4000, 16000};
    models = {50, 100};
  }
  const std::vector<bench::DatasetEntry> entries = bench::read_stats(dataset);
  const auto f1 = bench::mapping("barycenter-distance");
  const auto f3 = bench::mapping("integral-geodesic");
  const auto radius = bench::measuring("radius-avg");

  std::printf("sfx bench_scaling%s: wall seconds per stage (one thread) and throughput\n\n", quick ? " (--quick)" : "");
  std::printf("%-16s %2s %9s %8s | %8s %8s %8s %8s %8s %8s | %9s %9s %9s | %8s\n", "mesh", "k", "faces", "nodes",
              "load s", "f1 s", "f3 s", "G^f s", "phi s", "SF s", "load f/s", "f3 f/s", "G^f f/s", "RSS MB");
  std::vector<std::string> summary;
  const std::string tmp = "/tmp/sfx-bench-scaling-" + std::to_string(getpid()) + ".off";
  for (std::size_t target : sizes) {
    std::size_t best = 0, best_k = 0;
    double best_err = 1e300;
    for (std::size_t k = 0; k <= 5; ++k)
      for (std::size_t i = 0; i < entries.size(); ++i) {
        const double err = std::fabs(std::log(double(entries[i].faces) * std::pow(4.0, double(k)) / double(target)));
        if (err < best_err - 1e-9) {
          best_err = err;
          best = i;
          best_k = k;
        }
      }
    sfx::TriangleMesh mesh = sfx::load_mesh(dataset + "/" + entries[best].file);
    for (std::size_t k = 0; k < best_k; ++k) mesh = subdivide(mesh);
    sfx::write_mesh(mesh, tmp);
    const double t_load = timed([&] { mesh = sfx::load_mesh(tmp); });
    std::remove(tmp.c_str());
    sfx::ScalarField v1, v3;
    const double t_f1 = timed([&] { v1 = f1->evaluate(mesh); });
    const double t_f3 = timed([&] { v3 = f3->evaluate(mesh); });
    sfx::SkeletalGraph graph;
    const double t_graph = timed([&] { graph = sfx::build_skeletal_graph(mesh, v3); });
    const sfx::LazyMeshContext context(mesh);
    std::vector<double> phi;
    const double t_phi = timed([&] { phi = radius->evaluate({mesh, v3, graph, &context}); });
    sfx::SizeFunction sf;
    const double t_sf = timed([&] { sf = sfx::size_function(graph, phi); });
    const double faces = double(mesh.face_count());
    const std::string label = entries[best].file.substr(entries[best].file.find('/') + 1);
    std::printf("%-16s %2zu %9zu %8zu | %8.3f %8.3f %8.3f %8.3f %8.4f %8.6f | %9.2e %9.2e %9.2e | %8.1f\n",
                label.c_str(), best_k, mesh.face_count(), graph.nodes.size(), t_load, t_f1, t_f3, t_graph, t_phi, t_sf,
                faces / t_load, faces / t_f3, faces / t_graph, bench::peak_rss_mb());
    std::fflush(stdout);
    char line[512];
    std::snprintf(
        line, sizeof line,
        "summary: scaling %zu faces (%s, %zu subdivisions): load / f1 / f3 / G^f / phi / SF s | %.3f / %.3f / "
        "%.3f / %.3f / %.4f / %.6f (load %.2g, f3 %.2g faces/s) |  | ",
        mesh.face_count(), label.c_str(), best_k, t_load, t_f1, t_f3, t_graph, t_phi, t_sf, faces / t_load,
        faces / t_f3);
    summary.push_back(line);
  }

  // Distance matrix vs number of models: real diagrams, replicated.
  const std::size_t real = quick ? 6 : 40;
  std::vector<std::string> files;
  for (std::size_t i : bench::spread(entries.size(), real)) files.push_back(entries[i].file);
  std::vector<sfx::SizeFunction> diagrams;
  for (const bench::SizeGraph& g : bench::real_size_graphs(dataset, files, {"barycenter-distance"}, {"radius-avg"}))
    diagrams.push_back(sfx::size_function(g.nodes, g.edges, g.phi));
  std::size_t points = 0;
  for (const auto& d : diagrams) points += sfx::cornerpoint_count(d) + sfx::cornerline_count(d);
  std::printf(
      "\nDistance matrix (matching distance, 2 threads) of %zu real f1/radius-avg diagrams (mean %.1f "
      "points) replicated to N models\n",
      diagrams.size(), double(points) / double(diagrams.size()));
  std::printf("%8s %12s %12s %14s\n", "models", "pairs", "seconds", "us / pair");
  for (std::size_t n : models) {
    std::vector<sfx::SizeFunction> fns;
    for (std::size_t k = 0; k < n; ++k) fns.push_back(diagrams[k % diagrams.size()]);
    sfx::DistanceMatrix m;
    double t = 1e300;
    for (int rep = 0; rep < (quick ? 1 : 3); ++rep)
      t = std::min(t, timed([&] { m = sfx::distance_matrix(fns, sfx::matching_distance, 2); }));
    const double pairs = double(n) * double(n - 1) / 2;
    std::printf("%8zu %12.0f %12.4f %14.3f\n", n, pairs, t, 1e6 * t / pairs);
    char line[256];
    std::snprintf(line, sizeof line,
                  "summary: distance matrix vs models, %zu real diagrams (2 threads) | %.4f s, %.3f us/pair |  | ", n,
                  t, 1e6 * t / pairs);
    summary.push_back(line);
  }
  std::printf("peak RSS %.1f MB\n", bench::peak_rss_mb());
  for (const std::string& line : summary) std::printf("%s\n", line.c_str());
  std::printf("summary: bench_scaling peak RSS | %.1f MB |  | \n", bench::peak_rss_mb());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_scaling: %s\n", e.what());
  return 1;
}
