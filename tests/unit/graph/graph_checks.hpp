// Structural facts about a skeletal graph that the graph tests compare against known answers.
#pragma once

#include <algorithm>
#include <vector>

#include <sfx/skeletal_graph.hpp>

namespace sfx::testing {

inline std::vector<std::size_t> degrees(const SkeletalGraph& g) {
  std::vector<std::size_t> d(g.node_count(), 0);
  for (const auto& arc : g.arcs) ++d[arc.lower], ++d[arc.upper];
  return d;
}

inline std::vector<std::size_t> sorted_degrees(const SkeletalGraph& g) {
  auto d = degrees(g);
  std::sort(d.begin(), d.end());
  return d;
}

inline double total_area(const SkeletalGraph& g) {
  double a = 0;
  for (const auto& n : g.nodes) a += n.area;
  return a;
}

// A simple path visiting the nodes in interval order 0, 1, 2, ...
inline bool is_interval_path(const SkeletalGraph& g) {
  if (g.arc_count() + 1 != g.node_count()) return false;
  for (std::size_t n = 0; n < g.node_count(); ++n)
    if (g.nodes[n].interval != n) return false;
  for (const auto& arc : g.arcs)
    if (arc.upper != arc.lower + 1 || arc.level != arc.lower) return false;
  return connected_components(g) == 1;
}

}  // namespace sfx::testing
