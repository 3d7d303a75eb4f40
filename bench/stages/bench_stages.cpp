// bench_stages: the pipeline stage by stage on the real dataset, single thread except the
// distance matrices (2 threads, as the target "400 x 400 < 0.2 s on 2 cores" is stated).
//
//   bench_stages [--quick] [--dataset DIR] [--meshes N]
//   bench_stages --load-only [--threads T] [--dataset DIR] [--meshes N]
//
// --load-only only loads and validates the meshes on T threads (default 2) and prints the wall
// time: the reference of the full-sweep target (cold sweep <= 5x load-only), measured the way
// `sfx run -j T` loads.
//
// Per model: load+validate (sfx::load_mesh: parse, validate, repair, normalize), each of the 4
// mapping functions, G^f (15 levels) per mapping, each of the 12 measuring functions per G^f, the
// size function per (mapping, measuring). Then the 48 distance matrices (matching distance) and
// their retrieval evaluation (every model a query). CPU seconds for the per-model stages (one
// thread: immune to other jobs on the machine), wall seconds for the matrices. Prints the time
// per stage, per model and the throughput, bytes per descriptor and the peak RSS.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <sfx/persistence/diagram_io.hpp>
#include <sfx/persistence/distances.hpp>
#include <sfx/retrieval/retrieval.hpp>

#include "bench_support.hpp"

namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) try {
  bool quick = false, load_only = false;
  int threads = 2;
  std::string dataset = SFX_BENCH_DATASET_DIR;
  std::size_t mesh_count = 0;  // 0 = all
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    else if (a == "--dataset" && i + 1 < argc)
      dataset = argv[++i];
    else if (a == "--meshes" && i + 1 < argc)
      mesh_count = std::stoul(argv[++i]);
    else if (a == "--load-only")
      load_only = true;
    else if (a == "--threads" && i + 1 < argc)
      threads = std::max(1, std::stoi(argv[++i]));
    else
      throw sfx::ConfigError(
          "bench_stages: unknown or incomplete option '" + a +
          "' (usage: bench_stages [--quick] [--dataset DIR] [--meshes N] [--load-only [--threads T]])");
  }
  const std::vector<bench::DatasetEntry> entries = bench::read_stats(dataset);
  if (quick) mesh_count = 8;
  if (mesh_count == 0 || mesh_count > entries.size()) mesh_count = entries.size();
  std::vector<std::size_t> pick = bench::spread(entries.size(), mesh_count);
  if (quick) {  // 4 neighbouring pairs (SHREC lists each class contiguously), so evaluation has queries
    pick.clear();
    for (std::size_t i : bench::spread(entries.size() - 1, 4)) pick.insert(pick.end(), {i, i + 1});
  }
  if (load_only) {
    std::atomic<std::size_t> next{0}, faces{0};
    const double t0 = bench::wall_seconds();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        for (std::size_t k; (k = next++) < pick.size();)
          faces += sfx::load_mesh(dataset + "/" + entries[pick[k]].file).face_count();
      });
    for (auto& t : pool) t.join();
    const double wall = bench::wall_seconds() - t0;
    std::printf("load+validate only: %zu models, %zu faces, %d threads: %.3f s wall (%.3g faces/s), peak RSS %.1f MB\n",
                pick.size(), faces.load(), threads, wall, double(faces.load()) / wall, bench::peak_rss_mb());
    return 0;
  }

  const std::vector<std::string> mapping_names{"barycenter-distance", "bounding-sphere-distance", "integral-geodesic",
                                               "curvature-geodesic"};
  const std::vector<std::string> measuring_names{
      "area",         "radius-min",     "radius-max",  "radius-avg",  "boundary-up-length", "boundary-down-length",
      "cone-up-area", "cone-down-area", "bbox-pair-1", "bbox-pair-2", "bbox-pair-3",        "mapping-value"};
  std::vector<std::unique_ptr<sfx::MappingFunction>> maps;
  std::vector<std::unique_ptr<sfx::MeasuringFunction>> measures;
  for (const auto& m : mapping_names) maps.push_back(bench::mapping(m));
  for (const auto& m : measuring_names) measures.push_back(bench::measuring(m));

  double t_load = 0, t_skeleton = 0, t_measuring = 0, t_sf = 0;
  std::vector<double> t_map(maps.size(), 0.0);
  std::size_t faces = 0, nodes = 0, graphs = 0;
  std::vector<std::vector<sfx::SizeFunction>> descriptors(maps.size() * measures.size());
  std::vector<int> labels;
  std::map<std::string, int> class_ids;
  for (std::size_t i : pick) {
    double t0 = bench::cpu_seconds();
    const sfx::TriangleMesh mesh = sfx::load_mesh(dataset + "/" + entries[i].file);
    t_load += bench::cpu_seconds() - t0;
    faces += mesh.face_count();
    labels.push_back(class_ids.emplace(entries[i].cls, static_cast<int>(class_ids.size())).first->second);
    const sfx::LazyMeshContext context(mesh);
    for (std::size_t a = 0; a < maps.size(); ++a) {
      t0 = bench::cpu_seconds();
      const sfx::ScalarField f = maps[a]->evaluate_in(mesh, context);
      t_map[a] += bench::cpu_seconds() - t0;
      t0 = bench::cpu_seconds();
      const sfx::SkeletalGraph g = sfx::build_skeletal_graph(mesh, f);
      t_skeleton += bench::cpu_seconds() - t0;
      nodes += g.nodes.size();
      ++graphs;
      for (std::size_t b = 0; b < measures.size(); ++b) {
        t0 = bench::cpu_seconds();
        const std::vector<double> phi = measures[b]->evaluate({mesh, f, g, &context});
        t_measuring += bench::cpu_seconds() - t0;
        t0 = bench::cpu_seconds();
        descriptors[a * measures.size() + b].push_back(sfx::size_function(g, phi));
        t_sf += bench::cpu_seconds() - t0;
      }
    }
  }

  double t_matrix = 0, t_eval = 0, pr_best = -1;
  std::string best;
  std::size_t bytes = 0, bytes_max = 0, descriptor_count = 0;
  std::vector<std::size_t> stored;                      // the exact binary form (version 1), per size function
  std::vector<std::size_t> compact;                     // the compact binary32 form (version 2)
  double worst_error_ratio = 0;                         // max over size functions of d_match(sf, compact) / bound
  double worst_matrix_change = 0, worst_pr_change = 0;  // matrices and PR area from the compact forms
  for (std::size_t d = 0; d < descriptors.size(); ++d) {
    double t0 = bench::wall_seconds();
    const sfx::DistanceMatrix m = sfx::distance_matrix(descriptors[d], sfx::matching_distance, 2);
    t_matrix += bench::wall_seconds() - t0;
    t0 = bench::cpu_seconds();
    sfx::RetrievalInput input;
    input.n = m.count;
    input.distances = m.values.data();
    input.labels = labels;
    sfx::RetrievalMetrics metrics;
    try {
      metrics = sfx::evaluate_retrieval(input);
    } catch (const sfx::DataError& e) {  // e.g. a sample without two models of one class
      if (d == 0) std::printf("evaluation skipped: %s\n", e.what());
    }
    t_eval += bench::cpu_seconds() - t0;
    {  // The same descriptor from its compact (binary32) forms: how far do distances and PR move?
      std::vector<sfx::SizeFunction> rounded;
      for (const auto& sf : descriptors[d]) {
        const std::string bytes = sfx::encode_size_function(sf, sfx::DescriptorEncoding::compact_single);
        compact.push_back(bytes.size());
        rounded.push_back(sfx::decode_size_function(bytes));
        const double bound = sfx::compact_single_error_bound(sf);
        const double moved = sfx::matching_distance(sf, rounded.back());
        if (bound > 0) worst_error_ratio = std::max(worst_error_ratio, moved / bound);
      }
      const sfx::DistanceMatrix mc = sfx::distance_matrix(rounded, sfx::matching_distance, 2);
      for (std::size_t k = 0; k < m.values.size(); ++k)
        if (std::isfinite(m.values[k]))
          worst_matrix_change = std::max(worst_matrix_change, std::abs(mc.values[k] - m.values[k]));
      sfx::RetrievalInput ic = input;
      ic.distances = mc.values.data();
      try {
        worst_pr_change = std::max(worst_pr_change, std::abs(sfx::evaluate_retrieval(ic).pr_area - metrics.pr_area));
      } catch (const sfx::DataError&) {
      }
    }
    if (metrics.pr_area > pr_best) {
      pr_best = metrics.pr_area;
      best = mapping_names[d / measures.size()] + "/" + measuring_names[d % measures.size()];
    }
    for (const auto& sf : descriptors[d]) {
      // In memory: the two vectors' payload (what a descriptor costs in a cache or a matrix job).
      const std::size_t b =
          sf.cornerpoints.size() * sizeof(sfx::Cornerpoint) + sf.cornerlines.size() * sizeof(sfx::Cornerline);
      bytes += b;
      bytes_max = std::max(bytes_max, b);
      stored.push_back(sfx::encode_size_function(sf).size());
      ++descriptor_count;
    }
  }

  const double n = double(pick.size()), per_face = double(faces);
  std::printf(
      "sfx bench_stages%s: %zu models (%.0f faces on average), %zu G^f (%.1f nodes on average), "
      "%zu descriptors\n\n",
      quick ? " (--quick)" : "", pick.size(), per_face / n, graphs, double(nodes) / double(graphs), descriptors.size());
  std::printf("%-40s %10s %12s %14s\n", "stage", "seconds", "ms / model", "throughput");
  std::vector<std::string> summary;
  auto row = [&](const std::string& stage, double s, double units, const char* unit) {
    std::printf("%-40s %10.3f %12.3f %10.3g %s\n", stage.c_str(), s, 1e3 * s / n, units / s, unit);
    summary.push_back("summary: stage " + stage + " | " + fixed(s, 3) + " s, " + fixed(1e3 * s / n, 2) + " ms/model, " +
                      fixed(units / s, 0) + " " + unit + " |  | ");
  };
  row("load+validate (CPU)", t_load, per_face, "faces/s");
  double t_maps = 0;
  for (std::size_t a = 0; a < maps.size(); ++a) {
    row("mapping " + mapping_names[a] + " (CPU)", t_map[a], per_face, "faces/s");
    t_maps += t_map[a];
  }
  row("mapping, all 4 (CPU)", t_maps, per_face * 4, "faces/s");
  row("skeleton G^f, 4 per model (CPU)", t_skeleton, per_face * 4, "faces/s");
  row("measuring, 48 per model (CPU)", t_measuring, double(graphs * measures.size()), "graphs/s");
  row("size function, 48 per model (CPU)", t_sf, double(graphs * measures.size()), "graphs/s");
  const double pairs = double(descriptors.size()) * n * (n - 1) / 2;
  row("48 distance matrices (wall, 2 thr)", t_matrix, pairs, "pairs/s");
  row("evaluation of 48 matrices (CPU)", t_eval, double(descriptors.size()), "matrices/s");
  const double per_model = t_load + t_maps + t_skeleton + t_measuring + t_sf;
  std::printf("%-40s %10.3f %12.3f   (%.2fx load+validate)\n", "per-model stages, total (CPU)", per_model,
              1e3 * per_model / n, per_model / t_load);
  std::printf("\nbytes per descriptor (in memory): mean %.0f, max %zu\n", double(bytes) / double(descriptor_count),
              bytes_max);
  std::sort(stored.begin(), stored.end());
  const auto stored_at = [&](double q) {
    return stored[std::min(stored.size() - 1, std::size_t(q * double(stored.size())))];
  };
  const std::size_t over =
      static_cast<std::size_t>(stored.end() - std::upper_bound(stored.begin(), stored.end(), 1024));
  double stored_mean = 0;
  for (std::size_t b : stored) stored_mean += double(b) / double(stored.size());
  std::printf("bytes per descriptor (stored binary): mean %.0f, median %zu, p99 %zu, max %zu; %zu of %zu over 1 KB\n",
              stored_mean, stored_at(0.5), stored_at(0.99), stored.back(), over, stored.size());
  std::sort(compact.begin(), compact.end());
  const auto compact_at = [&](double q) {
    return compact[std::min(compact.size() - 1, std::size_t(q * double(compact.size())))];
  };
  const std::size_t compact_over =
      static_cast<std::size_t>(compact.end() - std::upper_bound(compact.begin(), compact.end(), 1024));
  double compact_mean = 0;
  for (std::size_t b : compact) compact_mean += double(b) / double(compact.size());
  std::printf(
      "bytes per descriptor (compact binary32): mean %.0f, median %zu, p99 %zu, max %zu; %zu of %zu over 1 KB\n",
      compact_mean, compact_at(0.5), compact_at(0.99), compact.back(), compact_over, compact.size());
  std::printf(
      "compact forms: d_match(exact, compact) <= %.3f x its bound 2^-24 max|v|; distance matrices change by "
      "at most %.3g, PR area by at most %.3g\n",
      worst_error_ratio, worst_matrix_change, worst_pr_change);
  std::printf("best descriptor by PR area: %s (%.3f)\n", best.c_str(), pr_best);
  std::printf("peak RSS %.1f MB\n", bench::peak_rss_mb());
  // One line per figure for bench/run_all.sh's summary table.
  for (const std::string& line : summary) std::printf("%s\n", line.c_str());
  std::printf("summary: bytes per descriptor, in memory (mean / max) | %.0f / %zu B |  | \n",
              double(bytes) / double(descriptor_count), bytes_max);
  std::printf(
      "summary: bytes per descriptor, exact binary (mean / p99 / max) | %.0f / %zu / %zu B, %zu of %zu over 1 KB"
      " |  | \n",
      stored_mean, stored_at(0.99), stored.back(), over, stored.size());
  std::printf(
      "summary: bytes per descriptor, compact binary32 (mean / p99 / max) | %.0f / %zu / %zu B, %zu of %zu over "
      "1 KB; matrices move <= %.2g, PR area <= %.2g | <= 1024 B | %s\n",
      compact_mean, compact_at(0.99), compact.back(), compact_over, compact.size(), worst_matrix_change,
      worst_pr_change, compact.back() <= 1024 && worst_error_ratio <= 1.0 + 1e-9 ? "met" : "MISSED");
  std::printf("summary: bench_stages peak RSS | %.1f MB |  | \n", bench::peak_rss_mb());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_stages: %s\n", e.what());
  return 1;
}
