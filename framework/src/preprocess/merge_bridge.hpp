// Internal: the geometry of `components: {policy: merge-by-hull}` that needs no boolean operation
// (merge_bridge.cpp): closest vertex pairs between disjoint components (kd-trees) and the convex
// hull that bridges one gap. Kept apart from the corefinement TU so that each compiles alone.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "preprocess/cgal_soup.hpp"

namespace sfx::detail {

using PmpPoint = PmpKernel::Point_3;

// The closest pair of vertices between components a < b.
struct ClosestPair {
  std::size_t a = 0, b = 0;
  double gap = 0;  // |p - q|
  PmpPoint p, q;   // p a vertex of a, q a vertex of b
};

// All pairs of `components` (each a non-empty vertex set), sorted by (gap, a, b): the order in
// which Kruskal's algorithm takes them. One kd-tree per component; each pair queries the larger
// component's tree with the smaller one's vertices.
std::vector<ClosestPair> closest_vertex_pairs(const std::vector<std::vector<PmpPoint>>& components);

// The vertices of `points` within `radius` of `centre`, or the `min_count` nearest ones when
// fewer are that close (a coarse mesh must still give the hull some extent on that side).
std::vector<PmpPoint> points_near(const std::vector<PmpPoint>& points, const PmpPoint& centre, double radius,
                                  std::size_t min_count);

// Convex hull of the points as a closed triangle mesh; an empty mesh when the points are
// coplanar (no volume to bridge with).
PmpMesh hull_of(const std::vector<PmpPoint>& points);

// The connected sum of two disjoint closed triangle meshes through a thin tube: the face of `a`
// at vertex p that looks most towards q and the face of `b` at q that looks most towards p are
// removed and their boundaries joined by six triangles (the three vertex pairings tried, the
// shortest kept). No boolean operation, so self-intersecting inputs are fine; genus(a) + genus(b)
// is kept. The fallback bridge when a hull cannot be united. p and q must be vertices.
PmpMesh tube_join(const PmpMesh& a, const PmpPoint& p, const PmpMesh& b, const PmpPoint& q, const std::string& context);

}  // namespace sfx::detail
