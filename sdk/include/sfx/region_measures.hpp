// What the measuring functions of paper §4.3 share, header-only so that a measuring plugin needs
// nothing but the SDK: the finite-value contract, the extremum tests of a region, the radii of a
// region, the pseudo-cone area, sums over one side of a region's boundary, and the distances to
// the bounding-box face pairs. Each built-in measuring plugin combines these in its own file.
//
// Every function that takes a graph checks what it reads (check_skeletal_graph, or the node it
// looks at) and throws sfx::DataError naming the node or arc and what is wrong.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <sfx/error.hpp>
#include <sfx/geometry.hpp>
#include <sfx/plugin.hpp>
#include <sfx/skeletal_graph.hpp>

namespace sfx {

// "skeletal graph node N", the prefix of every message about a node.
inline std::string graph_node_name(std::size_t node) { return "skeletal graph node " + std::to_string(node); }

// The contract of MeasuringFunction is one finite value per node: a NaN/inf always comes from
// non-finite geometry upstream, so name the node instead of passing it on. Returns `values`.
inline std::vector<double> require_finite(std::vector<double> values, const char* what) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw DataError(graph_node_name(i) + ": " + what + " is not finite (" + std::to_string(values[i]) +
                      "); the region's geometry contains NaN or infinite coordinates");
  return values;
}

// Which part of a region's boundary B(R): B+(R), the components whose outgoing direction is
// ascending (the region is the arc's `lower`), or B-(R), the descending ones (it is `upper`).
enum class BoundarySide { ascending, descending };

namespace detail {
inline bool all_outgoing(const SkeletalGraph& graph, NodeId node, bool ascending) {
  if (node >= graph.nodes.size())
    throw DataError(graph_node_name(node) + " does not exist; the graph has " + std::to_string(graph.nodes.size()) +
                    " nodes");
  for (ArcId a : graph.nodes[node].boundary) {
    if (a >= graph.arcs.size())
      throw DataError(graph_node_name(node) + " lists boundary arc " + std::to_string(a) + ", but the graph has only " +
                      std::to_string(graph.arcs.size()) + " arcs");
    if (graph.arcs[a].ascending_from(node) != ascending) return false;
  }
  return true;
}
}  // namespace detail

// Paper §4.3: R is a minimum (resp. maximum) of f when every outgoing direction of B(R) is
// ascending (resp. descending). A region without boundary (the whole surface) is both.
inline bool is_minimum_region(const SkeletalGraph& graph, NodeId node) {
  return detail::all_outgoing(graph, node, /*ascending=*/true);
}
inline bool is_maximum_region(const SkeletalGraph& graph, NodeId node) {
  return detail::all_outgoing(graph, node, /*ascending=*/false);
}

// Sum of per_arc(arc) over the components of B+(R) (ascending) resp. B-(R) (descending) of every
// node, with the paper's convention: "if all outgoing directions of f for B(R) are ascending
// (resp. descending), we label R as a minimum (resp. maximum) and assume the length of B+(R)
// (resp. B-(R)) to be zero". Taken literally: on a minimum region B+ counts as zero although it
// is the whole boundary, and B- is empty; on a maximum region B- counts as zero and B+ is empty.
// So the sum vanishes on every extremal region (leaf of G^f) and is the plain sum elsewhere.
template <class PerArc>
std::vector<double> boundary_side_sums(const SkeletalGraph& graph, BoundarySide side, PerArc per_arc) {
  check_skeletal_graph(graph);
  const bool ascending = side == BoundarySide::ascending;
  std::vector<double> out(graph.nodes.size(), 0.0);
  for (NodeId n = 0; n < graph.nodes.size(); ++n) {
    if (ascending ? is_minimum_region(graph, n) : is_maximum_region(graph, n)) continue;
    for (ArcId a : graph.nodes[n].boundary)
      if (graph.arcs[a].ascending_from(n) == ascending) out[n] += per_arc(graph.arcs[a]);
  }
  return out;
}

// Distances of the region's barycenter C (Region::barycenter, the area-weighted centroid of its
// triangle pieces) from its vertices (Region::vertices: original mesh vertices and contour points).
struct RegionRadii {
  double min = 0, max = 0, mean = 0;
};

// Throws DataError for a region without vertices.
inline RegionRadii region_radii(const Region& region) {
  if (region.vertices.empty())
    throw DataError("region of interval " + std::to_string(region.interval) +
                    " has no vertices, so its radius is undefined; the skeletal graph is malformed");
  RegionRadii r;
  r.min = std::numeric_limits<double>::infinity();
  r.max = 0;
  double sum = 0;
  for (const auto& v : region.vertices) {
    const double d = distance(region.barycenter, v);
    r.min = std::min(r.min, d);
    r.max = std::max(r.max, d);
    sum += d;
  }
  r.mean = sum / static_cast<double>(region.vertices.size());
  return r;
}

// The radii of every node, in node order; throws DataError naming the node if one is undefined
// or not finite.
inline std::vector<RegionRadii> region_radii(const SkeletalGraph& graph) {
  std::vector<RegionRadii> out;
  out.reserve(graph.nodes.size());
  for (std::size_t n = 0; n < graph.nodes.size(); ++n) {
    try {
      out.push_back(region_radii(graph.nodes[n]));
    } catch (const DataError& e) {
      throw DataError(graph_node_name(n) + ": " + e.what());
    }
    const auto& r = out.back();
    if (!std::isfinite(r.min) || !std::isfinite(r.max) || !std::isfinite(r.mean))
      throw DataError(graph_node_name(n) +
                      ": radius is not finite; the region's barycenter or vertices contain NaN or "
                      "infinite coordinates");
  }
  return out;
}

// Lateral area of the pseudo-cone with the closed polyline `base` and vertex `apex`:
// sum over k of area(apex, base[k], base[k+1]), the last point joining the first.
inline double pseudo_cone_area(const std::vector<Vec3>& base, const Vec3& apex) {
  double area = 0;
  for (std::size_t k = 0; k < base.size(); ++k) area += triangle_area(apex, base[k], base[(k + 1) % base.size()]);
  return area;
}

// Centres P1..P6 of the faces of the mesh's minimal oriented bounding box, ordered by increasing
// face area: from input.context when the framework shares one box per mesh, else computed here.
inline std::array<Vec3, 6> box_face_centers(const SizeGraphInput& input) {
  if (input.context) return input.context->box_face_centers();
  return make_mesh_context(input.mesh)->box_face_centers();
}

// phi_{P_{2p-1},P_{2p}}(v_R) = min(|C_R - P_{2p-1}|, |C_R - P_{2p}|) for pair p in {1, 2, 3}:
// C_R is the node's embedding (Region::barycenter), `face_centers` P_1..P_6 ordered by increasing
// face area (box_face_centers). Throws sfx::Error on a bad p.
inline std::vector<double> face_pair_distances(const SkeletalGraph& graph, const std::array<Vec3, 6>& face_centers,
                                               int pair) {
  if (pair < 1 || pair > 3)
    throw Error("bounding-box face pair " + std::to_string(pair) +
                " does not exist; the pairs (P1,P2), (P3,P4), (P5,P6) are numbered 1 to 3");
  const Vec3& p = face_centers[2 * (pair - 1)];
  const Vec3& q = face_centers[2 * (pair - 1) + 1];
  std::vector<double> out;
  out.reserve(graph.nodes.size());
  for (const auto& r : graph.nodes) out.push_back(std::min(distance(r.barycenter, p), distance(r.barycenter, q)));
  return require_finite(std::move(out), "distance to the bounding-box faces");
}

}  // namespace sfx
