#include <sfx/measures.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <sfx/error.hpp>

namespace sfx {

namespace {

std::string node_name(std::size_t node) { return "skeletal graph node " + std::to_string(node); }
std::string arc_name(std::size_t arc) { return "skeletal graph arc " + std::to_string(arc); }

// The contract of MeasuringFunction is one finite value per node: a NaN/inf here always comes
// from non-finite geometry upstream, so name the node instead of passing it on.
std::vector<double> checked(std::vector<double> values, const char* what) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw DataError(node_name(i) + ": " + what + " is not finite (" + std::to_string(values[i]) +
                      "); the region's geometry contains NaN or infinite coordinates");
  return values;
}

bool all_outgoing(const SkeletalGraph& graph, NodeId node, bool ascending) {
  if (node >= graph.nodes.size())
    throw DataError(node_name(node) + " does not exist; the graph has " +
                    std::to_string(graph.nodes.size()) + " nodes");
  for (ArcId a : graph.nodes[node].boundary) {
    if (a >= graph.arcs.size())
      throw DataError(node_name(node) + " lists boundary arc " + std::to_string(a) +
                      ", but the graph has only " + std::to_string(graph.arcs.size()) + " arcs");
    if (graph.arcs[a].ascending_from(node) != ascending) return false;
  }
  return true;
}

bool counts_zero(const SkeletalGraph& graph, NodeId node, BoundarySide side) {
  // Paper convention (see measures.hpp): a minimum zeroes B+, a maximum zeroes B-; the other
  // side of an extremal region is empty and sums to zero by itself.
  return side == BoundarySide::ascending ? is_minimum_region(graph, node)
                                         : is_maximum_region(graph, node);
}

bool on_side(const BoundaryComponent& arc, NodeId node, BoundarySide side) {
  return arc.ascending_from(node) == (side == BoundarySide::ascending);
}

template <class PerArc>
std::vector<double> boundary_sum(const SkeletalGraph& graph, BoundarySide side, PerArc per_arc) {
  check_skeletal_graph(graph);
  std::vector<double> out(graph.nodes.size(), 0.0);
  for (NodeId n = 0; n < graph.nodes.size(); ++n) {
    if (counts_zero(graph, n, side)) continue;
    for (ArcId a : graph.nodes[n].boundary)
      if (on_side(graph.arcs[a], n, side)) out[n] += per_arc(graph.arcs[a]);
  }
  return out;
}

}  // namespace

void check_skeletal_graph(const SkeletalGraph& graph) {
  const std::size_t nodes = graph.nodes.size();
  const std::size_t arcs = graph.arcs.size();
  for (std::size_t a = 0; a < arcs; ++a) {
    const auto& arc = graph.arcs[a];
    if (arc.lower >= nodes || arc.upper >= nodes)
      throw DataError(arc_name(a) + " joins nodes " + std::to_string(arc.lower) + " and " +
                      std::to_string(arc.upper) + ", but the graph has only " + std::to_string(nodes) +
                      " nodes");
    if (arc.lower == arc.upper)
      throw DataError(arc_name(a) + " joins node " + std::to_string(arc.lower) +
                      " to itself; a contour separates two distinct regions");
  }
  // Each arc must appear exactly once in the boundary of each of its two ends.
  std::vector<int> seen_lower(arcs, 0), seen_upper(arcs, 0);
  for (std::size_t n = 0; n < nodes; ++n) {
    for (ArcId a : graph.nodes[n].boundary) {
      if (a >= arcs)
        throw DataError(node_name(n) + " lists boundary arc " + std::to_string(a) +
                        ", but the graph has only " + std::to_string(arcs) + " arcs");
      const auto& arc = graph.arcs[a];
      if (arc.lower == n)
        ++seen_lower[a];
      else if (arc.upper == n)
        ++seen_upper[a];
      else
        throw DataError(node_name(n) + " lists boundary arc " + std::to_string(a) +
                        ", which joins nodes " + std::to_string(arc.lower) + " and " +
                        std::to_string(arc.upper) + " instead");
    }
  }
  for (std::size_t a = 0; a < arcs; ++a) {
    if (seen_lower[a] != 1 || seen_upper[a] != 1)
      throw DataError(arc_name(a) + " appears " + std::to_string(seen_lower[a]) +
                      " time(s) in the boundary of its lower node " +
                      std::to_string(graph.arcs[a].lower) + " and " + std::to_string(seen_upper[a]) +
                      " time(s) in that of its upper node " + std::to_string(graph.arcs[a].upper) +
                      "; expected once in each");
  }
}

bool is_minimum_region(const SkeletalGraph& graph, NodeId node) {
  return all_outgoing(graph, node, /*ascending=*/true);
}

bool is_maximum_region(const SkeletalGraph& graph, NodeId node) {
  return all_outgoing(graph, node, /*ascending=*/false);
}

std::vector<double> region_areas(const SkeletalGraph& graph) {
  std::vector<double> out;
  out.reserve(graph.nodes.size());
  for (const auto& r : graph.nodes) out.push_back(r.area);
  return checked(std::move(out), "area");
}

RegionRadii region_radii(const Region& region) {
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

std::vector<RegionRadii> region_radii(const SkeletalGraph& graph) {
  std::vector<RegionRadii> out;
  out.reserve(graph.nodes.size());
  for (std::size_t n = 0; n < graph.nodes.size(); ++n) {
    try {
      out.push_back(region_radii(graph.nodes[n]));
    } catch (const DataError& e) {
      throw DataError(node_name(n) + ": " + e.what());
    }
    const auto& r = out.back();
    if (!std::isfinite(r.min) || !std::isfinite(r.max) || !std::isfinite(r.mean))
      throw DataError(node_name(n) +
                      ": radius is not finite; the region's barycenter or vertices contain NaN or "
                      "infinite coordinates");
  }
  return out;
}

double pseudo_cone_area(const std::vector<Vec3>& base, const Vec3& apex) {
  double area = 0;
  for (std::size_t k = 0; k < base.size(); ++k)
    area += triangle_area(apex, base[k], base[(k + 1) % base.size()]);
  return area;
}

std::vector<double> boundary_lengths(const SkeletalGraph& graph, BoundarySide side) {
  return checked(boundary_sum(graph, side, [](const BoundaryComponent& arc) { return arc.length; }),
                 "boundary length");
}

std::vector<double> boundary_cone_areas(const SkeletalGraph& graph, BoundarySide side) {
  return checked(boundary_sum(graph, side,
                              [](const BoundaryComponent& arc) {
                                return pseudo_cone_area(arc.polyline, arc.barycenter);
                              }),
                 "pseudo-cone area");
}

std::vector<double> face_pair_distances(const SkeletalGraph& graph,
                                        const std::array<Vec3, 6>& face_centers, int pair) {
  if (pair < 1 || pair > 3)
    throw Error("bounding-box face pair " + std::to_string(pair) +
                " does not exist; the pairs (P1,P2), (P3,P4), (P5,P6) are numbered 1 to 3");
  const Vec3& p = face_centers[2 * (pair - 1)];
  const Vec3& q = face_centers[2 * (pair - 1) + 1];
  std::vector<double> out;
  out.reserve(graph.nodes.size());
  for (const auto& r : graph.nodes)
    out.push_back(std::min(distance(r.barycenter, p), distance(r.barycenter, q)));
  return checked(std::move(out), "distance to the bounding-box faces");
}

std::vector<double> mapping_values(const SkeletalGraph& graph) {
  std::vector<double> out;
  out.reserve(graph.nodes.size());
  for (const auto& r : graph.nodes) out.push_back(r.f_mean);
  return checked(std::move(out), "mean of f");
}

}  // namespace sfx
