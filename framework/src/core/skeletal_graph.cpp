#include <sfx/skeletal_graph.hpp>

#include <numeric>

namespace sfx {

std::size_t connected_components(const SkeletalGraph& graph) {
  std::vector<std::uint32_t> parent(graph.nodes.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::size_t components = graph.nodes.size();
  for (const auto& arc : graph.arcs) {
    auto a = find(arc.lower), b = find(arc.upper);
    if (a != b) {
      parent[a] = b;
      --components;
    }
  }
  return components;
}

std::size_t independent_cycles(const SkeletalGraph& graph) {
  // First Betti number of a graph: |E| - |V| + #components.
  return graph.arcs.size() + connected_components(graph) - graph.nodes.size();
}

}  // namespace sfx
