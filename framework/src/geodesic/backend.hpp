// Internal: the per-method engines behind MeshGeodesicSolver. Each CGAL engine lives in its own
// translation unit so that no file pays for more CGAL than it uses.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <sfx/geodesic/geodesic.hpp>
#include <sfx/mesh.hpp>

namespace sfx {

class MeshGeodesicSolver::Backend {
 public:
  virtual ~Backend() = default;
  // Sources are valid, distinct and non-empty (checked by MeshGeodesicSolver). Not thread-safe:
  // the solver serializes calls.
  virtual std::vector<double> distances(const std::vector<VertexId>& sources) = 0;

  std::mutex mutex;  // held by MeshGeodesicSolver around distances()
};

namespace detail {

std::unique_ptr<MeshGeodesicSolver::Backend> make_heat_backend(const TriangleMesh& mesh);
std::unique_ptr<MeshGeodesicSolver::Backend> make_exact_backend(const TriangleMesh& mesh);
std::unique_ptr<MeshGeodesicSolver::Backend> make_dijkstra_backend(const TriangleMesh& mesh);

// "geodesic (heat): <mesh source or 'mesh'>: " for error messages.
std::string geodesic_context(const TriangleMesh& mesh, GeodesicMethod method);

}  // namespace detail
}  // namespace sfx
