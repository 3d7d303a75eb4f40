// The skeletal graph G^f of paper §4.1: nodes are the regions between consecutive level sets of f,
// arcs are the connected components of the regions' boundaries (the contours).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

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
  std::size_t level = 0;       // index into SkeletalGraph::levels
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
  std::size_t interval = 0;          // 0 .. levels.size()
  double area = 0;                   // sum of the areas of its (clipped) triangle pieces
  Vec3 barycenter;                   // area-weighted centroid of its pieces: the node's embedding
  double f_mean = 0;                 // area-weighted mean of f over the region
  double f_min = 0, f_max = 0;       // range of f over the region (contour values included)
  std::vector<VertexId> mesh_vertices;  // original mesh vertices inside the region
  std::vector<Vec3> vertices;        // all its vertices: original ones, then contour points
  std::vector<ArcId> boundary;       // its boundary components (arcs), B(R) = B+(R) ∪ B-(R)
  int euler_characteristic = 0;      // χ of the region as a surface with boundary
  int genus = 0;                     // (2 - χ - b) / 2; > 0 means a handle (refinement failed)
};

struct SkeletalGraph {
  double f_min = 0, f_max = 0;
  std::vector<double> levels;          // strictly increasing, inside (f_min, f_max)
  std::vector<Region> nodes;
  std::vector<BoundaryComponent> arcs;
  int refinement_rounds = 0;           // extra rounds of levels inserted for topological consistency
  std::vector<std::string> warnings;   // e.g. constant field, refinement bound hit

  std::size_t node_count() const { return nodes.size(); }
  std::size_t arc_count() const { return arcs.size(); }
};

// Number of connected components and of independent cycles (first Betti number) of G^f.
std::size_t connected_components(const SkeletalGraph& graph);
std::size_t independent_cycles(const SkeletalGraph& graph);

}  // namespace sfx
