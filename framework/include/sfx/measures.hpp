// The measuring functions of paper §4.3 as plain algorithms on a skeletal graph G^f: each returns
// one value per node, in node order. The measuring-function plugins are thin adapters over these.
//
// Every function first checks that the graph is consistent (arc ends and region boundaries refer
// to existing elements and agree with each other) and that every value it returns is finite;
// otherwise it throws sfx::DataError naming the node or arc and what is wrong.
#pragma once

#include <array>
#include <vector>

#include <sfx/geometry.hpp>
#include <sfx/mesh.hpp>
#include <sfx/plugin.hpp>
#include <sfx/skeletal_graph.hpp>

namespace sfx {

// Which part of a region's boundary B(R): B+(R), the components whose outgoing direction is
// ascending (the region is the arc's `lower`), or B-(R), the descending ones (it is `upper`).
enum class BoundarySide { ascending, descending };

// Throws DataError if an arc joins a missing node or a node to itself, if a region lists a
// missing arc or an arc it is not an end of, or if an arc is missing from an end's boundary.
void check_skeletal_graph(const SkeletalGraph& graph);

// Paper §4.3: R is a minimum (resp. maximum) of f when every outgoing direction of B(R) is
// ascending (resp. descending). A region without boundary (the whole surface) is both.
bool is_minimum_region(const SkeletalGraph& graph, NodeId node);
bool is_maximum_region(const SkeletalGraph& graph, NodeId node);

// area(R): sum of the areas of the (clipped) triangles of R, i.e. Region::area.
std::vector<double> region_areas(const SkeletalGraph& graph);

// Distances of the region's barycenter C (Region::barycenter, the area-weighted centroid of its
// triangle pieces) from its vertices (Region::vertices: original mesh vertices and contour points).
struct RegionRadii {
  double min = 0, max = 0, mean = 0;
};
// Throws DataError for a region without vertices.
RegionRadii region_radii(const Region& region);
std::vector<RegionRadii> region_radii(const SkeletalGraph& graph);

// Lateral area of the pseudo-cone with the closed polyline `base` and vertex `apex`:
// sum over k of area(apex, base[k], base[k+1]), the last point joining the first.
double pseudo_cone_area(const std::vector<Vec3>& base, const Vec3& apex);

// Total length of B+(R) (ascending) resp. B-(R) (descending), with the paper's convention:
// "if all outgoing directions of f for B(R) are ascending (resp. descending), we label R as a
// minimum (resp. maximum) and assume the length of B+(R) (resp. B-(R)) to be zero". Taken
// literally: on a minimum region B+ counts as zero although it is the whole boundary, and B- is
// empty; on a maximum region B- counts as zero and B+ is empty. So both values vanish on every
// extremal region (leaf of G^f) and are the plain sums on every other region.
std::vector<double> boundary_lengths(const SkeletalGraph& graph, BoundarySide side);

// Sum over the components B_i of B+(R) resp. B-(R) of pseudo_cone_area(B_i.polyline,
// B_i.barycenter), zero on minimum/maximum regions exactly as boundary_lengths().
std::vector<double> boundary_cone_areas(const SkeletalGraph& graph, BoundarySide side);

// phi_{P_{2p-1},P_{2p}}(v_R) = min(|C_R - P_{2p-1}|, |C_R - P_{2p}|) for pair p in {1, 2, 3}:
// C_R is the node's embedding (Region::barycenter), P_1..P_6 the face centres of a box ordered
// by increasing face area (OrientedBox::face_centers_by_area()). Throws sfx::Error on a bad p.
std::vector<double> face_pair_distances(const SkeletalGraph& graph,
                                        const std::array<Vec3, 6>& face_centers, int pair);
// The same with the minimal oriented bounding box of the mesh vertices (computed once per call).
std::vector<double> bounding_box_pair_distances(const TriangleMesh& mesh, const SkeletalGraph& graph,
                                                int pair);

// The same, taking the box from input.context when the framework shares one for the mesh (one
// box per mesh instead of one per measuring function and mapping).
std::vector<double> bounding_box_pair_distances(const SizeGraphInput& input, int pair);

// Region::f_mean: the area-weighted mean of f over each region.
std::vector<double> mapping_values(const SkeletalGraph& graph);

}  // namespace sfx
