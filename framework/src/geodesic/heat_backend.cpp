// GeodesicMethod::heat: CGAL's heat method on the intrinsic Delaunay triangulation. The two
// sparse factorizations happen once in the constructor; each query is two back-substitutions.
#include <cmath>
#include <exception>

#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>

#include "geodesic/backend.hpp"
#include "geodesic/cgal_mesh.hpp"

namespace sfx::detail {
namespace {

using HeatMethod =
    CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<CgalMesh, CGAL::Heat_method_3::Intrinsic_Delaunay>;

class HeatBackend final : public GeodesicSolver::Backend {
 public:
  explicit HeatBackend(const TriangleMesh& mesh)
      : context_(geodesic_context(mesh, GeodesicMethod::heat)), mesh_(to_cgal_mesh(mesh, context_)) {
    distance_ = mesh_.add_property_map<CgalMesh::Vertex_index, double>("v:sfx_geodesic", 0.0).first;
    try {
      heat_ = std::make_unique<HeatMethod>(mesh_);
    } catch (const std::exception& e) {
      throw MeshError(context_ + "the heat-method factorization failed (" + e.what() +
                      "); degenerate or nearly degenerate triangles are the usual cause");
    }
  }

  std::vector<double> distances(const std::vector<VertexId>& sources) override {
    heat_->clear_sources();
    for (VertexId s : sources) heat_->add_source(CgalMesh::Vertex_index(s));
    try {
      heat_->estimate_geodesic_distances(distance_);
    } catch (const std::exception& e) {
      throw MeshError(context_ + "the heat-method solve failed (" + e.what() + ")");
    }
    std::vector<double> out(mesh_.number_of_vertices());
    for (CgalMesh::Vertex_index v : mesh_.vertices()) {
      const double d = distance_[v];
      if (!std::isfinite(d))
        throw MeshError(context_ + "the heat method gave a non-finite distance at vertex " +
                        std::to_string(static_cast<std::size_t>(v)) +
                        "; the mesh probably has degenerate triangles (try geodesic: dijkstra)");
      out[static_cast<std::size_t>(v)] = d;
    }
    return out;
  }

 private:
  std::string context_;
  CgalMesh mesh_;
  CgalMesh::Property_map<CgalMesh::Vertex_index, double> distance_;
  std::unique_ptr<HeatMethod> heat_;
};

}  // namespace

std::unique_ptr<GeodesicSolver::Backend> make_heat_backend(const TriangleMesh& mesh) {
  return std::make_unique<HeatBackend>(mesh);
}

}  // namespace sfx::detail
