// Geodesic distances on a triangle mesh (heat method, exact polyhedral, or edge-graph Dijkstra),
// farthest-point sampling and the normalized integral geodesic distance (paper §4.2, f3).
// CGAL stays in framework/src/geodesic/*.cpp.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <sfx/mesh.hpp>
#include <sfx/scalar_field.hpp>

namespace sfx {

class MeshContext;  // sfx/plugin.hpp

// heat:     the heat method on CGAL's intrinsic Delaunay triangulation (fast; ~1% mean error):
//           the values of CGAL's Heat_method_3 (same matrices, formulas and Eigen factorizations;
//           tested equal), with the per-query work on flat arrays (2-3x faster per query),
//           clamped by the Dijkstra edge-path distance, an upper bound of the true distance
//           (CGAL's heat kernel underflows beyond ~700 mean edge lengths from the source, e.g. on
//           long springs; there the result is the Dijkstra distance).
// exact:    CGAL Surface_mesh_shortest_path (Mitchell-Mount-Papadimitriou; exact polyhedral
//           distances, slow on large meshes).
// dijkstra: shortest paths along mesh edges (an upper bound; error depends on the triangulation).
enum class GeodesicMethod { heat, exact, dijkstra };

const char* to_string(GeodesicMethod method);
// "heat" | "exact" | "dijkstra"; anything else throws ConfigError listing the alternatives.
GeodesicMethod parse_geodesic_method(const std::string& name);
// The names accepted by parse_geodesic_method, in enum order (for plugin schemas).
std::vector<std::string> geodesic_method_names();

// Built once per mesh (the expensive part: for heat the two sparse factorizations), then answers
// many single- or multi-source queries. The mesh must outlive the solver and must be a connected,
// oriented 2-manifold triangle mesh without unused vertices (the constructor checks and throws
// MeshError naming the mesh and the offending element).
// Queries on one solver are serialized internally, so a const solver may be shared by threads.
class GeodesicSolver {
 public:
  explicit GeodesicSolver(const TriangleMesh& mesh, GeodesicMethod method = GeodesicMethod::heat);
  ~GeodesicSolver();
  GeodesicSolver(GeodesicSolver&&) noexcept;
  GeodesicSolver& operator=(GeodesicSolver&&) noexcept;
  GeodesicSolver(const GeodesicSolver&) = delete;
  GeodesicSolver& operator=(const GeodesicSolver&) = delete;

  // g(v, source) for every vertex v (0 at the source).
  std::vector<double> distances_from(VertexId source) const;
  // min over the sources of g(v, s), computed in one solve. Throws sfx::Error on an empty list or
  // a vertex id out of range. For heat, CGAL diffuses from all sources at once and takes the
  // nearest source potential; on SHREC meshes that is ~1.5x the error of the minimum of single
  // solves (human 1.off, 5 sources: mean |error| 0.020 vs 0.012 in the unit sphere), for one
  // solve instead of one per source.
  std::vector<double> distances_from(const std::vector<VertexId>& sources) const;

  const TriangleMesh& mesh() const { return *mesh_; }
  GeodesicMethod method() const { return method_; }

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
// MeshContext::shared; the result is bit-identical to building a new one).
ScalarField integral_geodesic_distance(const GeodesicSolver& solver, std::size_t samples);

// The GeodesicSolver of `method` on `mesh`, made once per mesh and shared through its context
// (key "sfx.geodesic-solver/<method>"): f3 and f4 on one mesh use one solver. `context` must be
// the context of `mesh`.
std::shared_ptr<const GeodesicSolver> shared_geodesic_solver(const MeshContext& context, const TriangleMesh& mesh,
                                                            GeodesicMethod method);

}  // namespace sfx
