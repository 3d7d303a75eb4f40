// Geodesic distances on a triangle mesh (heat method, exact polyhedral, or edge-graph Dijkstra),
// farthest-point sampling and the normalized integral geodesic distance (paper §4.2, f3).
// CGAL stays in framework/src/geodesic/*.cpp.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <sfx/geodesic_solver.hpp>
#include <sfx/mesh.hpp>
#include <sfx/scalar_field.hpp>

namespace sfx {

// The framework's GeodesicSolver (sfx/geodesic_solver.hpp) with its three engines:
// heat:     the heat method on CGAL's intrinsic Delaunay triangulation (fast; ~1% mean error):
//           the values of CGAL's Heat_method_3 (same matrices, formulas and Eigen factorizations;
//           tested equal), with the per-query work on flat arrays (2-3x faster per query),
//           clamped by the Dijkstra edge-path distance, an upper bound of the true distance
//           (CGAL's heat kernel underflows beyond ~700 mean edge lengths from the source, e.g. on
//           long springs; there the result is the Dijkstra distance).
// exact:    CGAL Surface_mesh_shortest_path (Mitchell-Mount-Papadimitriou; exact polyhedral
//           distances, slow on large meshes).
// dijkstra: shortest paths along mesh edges (an upper bound; error depends on the triangulation).
//
// The mesh must outlive the solver and must be a connected, oriented 2-manifold triangle mesh
// without unused vertices (the constructor checks and throws MeshError naming the mesh and the
// offending element). Queries are serialized internally.
class MeshGeodesicSolver final : public GeodesicSolver {
 public:
  explicit MeshGeodesicSolver(const TriangleMesh& mesh, GeodesicMethod method = GeodesicMethod::heat);
  ~MeshGeodesicSolver() override;
  MeshGeodesicSolver(MeshGeodesicSolver&&) noexcept;
  MeshGeodesicSolver& operator=(MeshGeodesicSolver&&) noexcept;
  MeshGeodesicSolver(const MeshGeodesicSolver&) = delete;
  MeshGeodesicSolver& operator=(const MeshGeodesicSolver&) = delete;

  using GeodesicSolver::distances_from;
  // For heat, CGAL diffuses from all sources at once and takes the nearest source potential; on
  // SHREC meshes that is ~1.5x the error of the minimum of single solves (human 1.off, 5 sources:
  // mean |error| 0.020 vs 0.012 in the unit sphere), for one solve instead of one per source.
  std::vector<double> distances_from(const std::vector<VertexId>& sources) const override;

  const TriangleMesh& mesh() const override { return *mesh_; }
  GeodesicMethod method() const override { return method_; }

  class Backend;  // one per method, defined in framework/src/geodesic/

 private:
  const TriangleMesh* mesh_;
  GeodesicMethod method_;
  std::unique_ptr<Backend> backend_;
};

// Farthest-point sampling: b_0 = the vertex farthest (Euclidean) from the surface's area-weighted
// barycenter (a rule independent of vertex order and pose; ties go to the lowest index), then
// b_{i+1} = argmax_v min_{j<=i} g(v, b_j) (ties: lowest index). Returns min(k, vertex count)
// samples (fewer if every vertex is already a sample). If distances_out is given it receives
// g(., b_i) for each sample, in sample order. Costs one geodesic query per sample.
std::vector<VertexId> farthest_point_samples(const GeodesicSolver& solver, std::size_t k,
                                             std::vector<std::vector<double>>* distances_out = nullptr);

// Hilaga et al.'s normalized integral geodesic distance (paper §4.2, f3):
//   f(v) = sum_i g(v, b_i) * area(b_i),
// {b_i} = farthest_point_samples(samples), area(b_i) = area of b_i's geodesic Voronoi cell (sum of
// the barycentric areas of the vertices whose nearest sample is b_i), then f <- (f - min)/(max - min)
// so that f lies in [0, 1] (all zeros when its spread is below 2% of its largest value: on a sphere,
// where f3 is constant, the estimate varies by 0.6%; SHREC 2007 meshes spread 12.6% and more).
// Invariant under rotation, translation and
// uniform scaling (up to the discretization of g).
ScalarField integral_geodesic_distance(const TriangleMesh& mesh, std::size_t samples,
                                       GeodesicMethod method = GeodesicMethod::heat);
// The same on a solver already built for the mesh (shared with other plugins through
// shared_geodesic_solver; the result is bit-identical to building a new one).
ScalarField integral_geodesic_distance(const GeodesicSolver& solver, std::size_t samples);

}  // namespace sfx
