// Shared by the benchmarks: timers, peak RSS, the dataset's stats.csv, the plugins (loaded from
// their built libraries through the registry, as `sfx` does) and real size graphs of SHREC meshes.
// Header-only; a bench target gets SFX_BENCH_PLUGIN_FILES and SFX_BENCH_DATASET_DIR from
// sfx_bench_uses_plugins() in bench/CMakeLists.txt.
#pragma once

#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <sfx/core/registry.hpp>
#include <sfx/error.hpp>
#include <sfx/geometry/mesh_context.hpp>
#include <sfx/graph/skeleton.hpp>
#include <sfx/mesh/mesh_io.hpp>
#include <sfx/persistence/persistence.hpp>

namespace bench {

inline double cpu_seconds() {  // process CPU time: immune to other jobs sharing the machine
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

inline double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

inline double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

struct DatasetEntry {
  std::string file, cls;
  std::size_t faces = 0;
};

// The dataset's stats.csv (file,class,vertices,faces,...), in file order.
inline std::vector<DatasetEntry> read_stats(const std::string& dir) {
  std::ifstream in(dir + "/stats.csv");
  if (!in) throw sfx::DataError(dir + "/stats.csv: cannot open; pass --dataset DIR (the SHREC 2007 watertight folder)");
  std::string line;
  std::getline(in, line);
  std::vector<DatasetEntry> out;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line, ',');
    if (cells.size() < 4) continue;
    out.push_back({cells[0], cells[1], static_cast<std::size_t>(std::stoul(cells[3]))});
  }
  if (out.empty()) throw sfx::DataError(dir + "/stats.csv: no models listed");
  return out;
}

// `count` entries evenly spaced over the dataset (all classes, all sizes).
inline std::vector<std::size_t> spread(std::size_t total, std::size_t count) {
  std::vector<std::size_t> pick;
  count = std::min(count, total);
  for (std::size_t j = 0; j < count; ++j) pick.push_back(j * total / count);
  return pick;
}

// Every plugin library the bench target was built with.
inline sfx::PluginRegistry& plugins() {
  struct Loaded {
    sfx::PluginRegistry registry;
    Loaded() {
      for (const std::string& file : split(SFX_BENCH_PLUGIN_FILES, '|')) registry.load_library(file);
    }
  };
  static Loaded loaded;
  return loaded.registry;
}

inline std::unique_ptr<sfx::MappingFunction> mapping(const std::string& name) {
  const sfx::RegisteredPlugin& p = plugins().get(sfx::PluginKind::mapping, name);
  return sfx::make_mapping(p, sfx::default_params(p.descriptor.params));
}

inline std::unique_ptr<sfx::MeasuringFunction> measuring(const std::string& name) {
  const sfx::RegisteredPlugin& p = plugins().get(sfx::PluginKind::measuring, name);
  return sfx::make_measuring(p, sfx::default_params(p.descriptor.params));
}

// A size graph as the persistence code sees it: node count, edges, φ.
struct SizeGraph {
  std::string label;  // mesh/mapping/measuring
  std::size_t nodes = 0;
  std::vector<std::array<std::uint32_t, 2>> edges;
  std::vector<double> phi;
};

inline SizeGraph size_graph(const sfx::SkeletalGraph& g, std::vector<double> phi, std::string label) {
  SizeGraph out{std::move(label), g.nodes.size(), {}, std::move(phi)};
  for (const auto& arc : g.arcs) out.edges.push_back({arc.lower, arc.upper});
  return out;
}

// Real size graphs: for each mesh, each mapping, G^f (15 levels, as the paper configs) and each
// measuring function on it.
inline std::vector<SizeGraph> real_size_graphs(const std::string& dataset, const std::vector<std::string>& files,
                                               const std::vector<std::string>& mappings,
                                               const std::vector<std::string>& measurings) {
  std::vector<std::unique_ptr<sfx::MappingFunction>> maps;
  std::vector<std::unique_ptr<sfx::MeasuringFunction>> measures;
  for (const auto& m : mappings) maps.push_back(mapping(m));
  for (const auto& m : measurings) measures.push_back(measuring(m));
  std::vector<SizeGraph> out;
  for (const std::string& file : files) {
    const sfx::TriangleMesh mesh = sfx::load_mesh(dataset + "/" + file);
    const sfx::LazyMeshContext context(mesh);
    for (std::size_t a = 0; a < maps.size(); ++a) {
      const sfx::ScalarField f = maps[a]->evaluate_in(mesh, context);
      const sfx::SkeletalGraph g = sfx::build_skeletal_graph(mesh, f);
      for (std::size_t b = 0; b < measures.size(); ++b)
        out.push_back(size_graph(g, measures[b]->evaluate({mesh, f, g, &context}),
                                 file + "/" + mappings[a] + "/" + measurings[b]));
    }
  }
  return out;
}

}  // namespace bench
