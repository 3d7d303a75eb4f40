// The skeletal graph G^f of paper §4.1: nodes are the regions between consecutive level sets of f,
// arcs are the connected components of the regions' boundaries (the contours).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <sfx/error.hpp>
#include <sfx/geometry.hpp>
#include <sfx/mesh.hpp>

namespace sfx {

using NodeId = std::uint32_t;
using ArcId = std::uint32_t;

// One contour: a closed polyline of the level set f = levels[level], shared by the region
// below it (f < level, `lower`) and the region above it (f > level, `upper`).
// Seen from `lower` its outgoing direction is ascending (f increases walking outward, so it
// belongs to B+(lower)); seen from `upper` it is descending (B-(upper)).
struct BoundaryComponent {
  std::size_t level = 0;  // index into SkeletalGraph::levels
  NodeId lower = 0;
  NodeId upper = 0;
  double length = 0;           // polyline length
  Vec3 barycenter;             // length-weighted centroid of the polyline
  std::vector<Vec3> polyline;  // ordered, closed (last point joins the first)

  bool ascending_from(NodeId region) const { return region == lower; }
  NodeId other(NodeId region) const { return region == lower ? upper : lower; }
};

// One region R: a maximal connected piece of surface whose f lies in one open interval
// (levels[interval-1], levels[interval]) of the partition of [f_min, f_max].
struct Region {
  std::size_t interval = 0;             // 0 .. levels.size()
  double area = 0;                      // sum of the areas of its (clipped) triangle pieces
  Vec3 barycenter;                      // area-weighted centroid of its pieces: the node's embedding
  double f_mean = 0;                    // area-weighted mean of f over the region
  double f_min = 0, f_max = 0;          // range of f over the region (contour values included)
  std::vector<VertexId> mesh_vertices;  // original mesh vertices inside the region
  std::vector<Vec3> vertices;           // all its vertices: original ones, then contour points
  std::vector<ArcId> boundary;          // its boundary components (arcs), B(R) = B+(R) ∪ B-(R)
  int euler_characteristic = 0;         // χ of the region as a surface with boundary
  int genus = 0;                        // (2 - χ - b) / 2; > 0 means a handle (refinement failed)
};

struct SkeletalGraph {
  double f_min = 0, f_max = 0;
  std::vector<double> levels;  // strictly increasing, inside (f_min, f_max)
  std::vector<Region> nodes;
  std::vector<BoundaryComponent> arcs;
  int refinement_rounds = 0;          // extra rounds of levels inserted for topological consistency
  std::vector<std::string> warnings;  // e.g. constant field, refinement bound hit

  std::size_t node_count() const { return nodes.size(); }
  std::size_t arc_count() const { return arcs.size(); }
};

// Number of connected components and of independent cycles (first Betti number) of G^f.
std::size_t connected_components(const SkeletalGraph& graph);
std::size_t independent_cycles(const SkeletalGraph& graph);

// Throws DataError if an arc joins a missing node or a node to itself, if a region lists a
// missing arc or an arc it is not an end of, or if an arc is missing from an end's boundary.
// Header-only: plugins and the graph cache check graphs they did not build the same way.
inline void check_skeletal_graph(const SkeletalGraph& graph) {
  const auto node_name = [](std::size_t n) { return "skeletal graph node " + std::to_string(n); };
  const auto arc_name = [](std::size_t a) { return "skeletal graph arc " + std::to_string(a); };
  const std::size_t nodes = graph.nodes.size();
  const std::size_t arcs = graph.arcs.size();
  for (std::size_t a = 0; a < arcs; ++a) {
    const auto& arc = graph.arcs[a];
    if (arc.lower >= nodes || arc.upper >= nodes)
      throw DataError(arc_name(a) + " joins nodes " + std::to_string(arc.lower) + " and " + std::to_string(arc.upper) +
                      ", but the graph has only " + std::to_string(nodes) + " nodes");
    if (arc.lower == arc.upper)
      throw DataError(arc_name(a) + " joins node " + std::to_string(arc.lower) +
                      " to itself; a contour separates two distinct regions");
  }
  // Each arc must appear exactly once in the boundary of each of its two ends.
  std::vector<int> seen_lower(arcs, 0), seen_upper(arcs, 0);
  for (std::size_t n = 0; n < nodes; ++n) {
    for (ArcId a : graph.nodes[n].boundary) {
      if (a >= arcs)
        throw DataError(node_name(n) + " lists boundary arc " + std::to_string(a) + ", but the graph has only " +
                        std::to_string(arcs) + " arcs");
      const auto& arc = graph.arcs[a];
      if (arc.lower == n)
        ++seen_lower[a];
      else if (arc.upper == n)
        ++seen_upper[a];
      else
        throw DataError(node_name(n) + " lists boundary arc " + std::to_string(a) + ", which joins nodes " +
                        std::to_string(arc.lower) + " and " + std::to_string(arc.upper) + " instead");
    }
  }
  for (std::size_t a = 0; a < arcs; ++a) {
    if (seen_lower[a] != 1 || seen_upper[a] != 1)
      throw DataError(arc_name(a) + " appears " + std::to_string(seen_lower[a]) +
                      " time(s) in the boundary of its lower node " + std::to_string(graph.arcs[a].lower) + " and " +
                      std::to_string(seen_upper[a]) + " time(s) in that of its upper node " +
                      std::to_string(graph.arcs[a].upper) + "; expected once in each");
  }
}

}  // namespace sfx
