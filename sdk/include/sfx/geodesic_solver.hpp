// Geodesic distances on the mesh, as plugins see them: an abstract solver (distances from a set
// of source vertices) that the framework implements with its heat, exact and Dijkstra engines,
// and one solver per mesh and method shared through the MeshContext (f3 and f4 use one).
// The engines (CGAL, Eigen) stay in libsfx; this header pulls in neither.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <sfx/mesh.hpp>

namespace sfx {

class MeshContext;  // sfx/plugin.hpp

// heat:     the heat method on an intrinsic Delaunay triangulation (fast; ~1% mean error),
//           clamped by the Dijkstra edge-path distance (an upper bound of the true distance);
// exact:    exact polyhedral shortest paths (Mitchell-Mount-Papadimitriou; slow on large meshes);
// dijkstra: shortest paths along mesh edges (an upper bound; error depends on the triangulation).
enum class GeodesicMethod { heat, exact, dijkstra };

const char* to_string(GeodesicMethod method);
// "heat" | "exact" | "dijkstra"; anything else throws ConfigError listing the alternatives.
GeodesicMethod parse_geodesic_method(const std::string& name);
// The names accepted by parse_geodesic_method, in enum order (for plugin schemas).
std::vector<std::string> geodesic_method_names();

// Built once per mesh (the expensive part: for heat two sparse factorizations), then answers many
// queries. Queries on one solver are serialized internally, so a const solver may be shared by
// threads.
class GeodesicSolver {
 public:
  virtual ~GeodesicSolver();  // defined in libsfx, which anchors the type there

  // min over the sources of g(v, s) for every vertex v, computed in one solve (0 at the sources,
  // up to the method's error). Throws sfx::Error on an empty list or a vertex id out of range.
  virtual std::vector<double> distances_from(const std::vector<VertexId>& sources) const = 0;
  // g(v, source) for every vertex v.
  std::vector<double> distances_from(VertexId source) const { return distances_from(std::vector<VertexId>{source}); }

  virtual const TriangleMesh& mesh() const = 0;
  virtual GeodesicMethod method() const = 0;
};

// A new solver of `method` on `mesh` (which must outlive it). The mesh must be a connected,
// oriented 2-manifold triangle mesh without unused vertices; else throws MeshError naming the
// mesh and the offending element.
std::unique_ptr<GeodesicSolver> make_geodesic_solver(const TriangleMesh& mesh,
                                                     GeodesicMethod method = GeodesicMethod::heat);

// The solver of `method` on `mesh`, made once per mesh and shared through its context (key
// "sfx.geodesic-solver/<method>"): every plugin asking for it on one mesh gets the same object,
// and its values equal those of make_geodesic_solver(mesh, method). `context` must be the
// context of `mesh`.
std::shared_ptr<const GeodesicSolver> shared_geodesic_solver(const MeshContext& context, const TriangleMesh& mesh,
                                                             GeodesicMethod method);

}  // namespace sfx
