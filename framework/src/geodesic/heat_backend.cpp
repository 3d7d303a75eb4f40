// GeodesicMethod::heat: CGAL's heat method on the intrinsic Delaunay triangulation. The two
// sparse factorizations happen once in the constructor; each query is two back-substitutions.
//
// The result is clamped between two rigorous bounds of the geodesic distance to the nearest
// source: the Euclidean distance (below) and the edge-path (Dijkstra) distance (above). A clamped
// value is never farther from the truth than the heat value. The upper bound matters on long
// thin shapes (SHREC springs): with CGAL's fixed time step t = h^2 (h the mean edge length) the
// heat kernel decays like exp(-d/h) and underflows beyond ~700 edge lengths, after which CGAL
// returns DBL_MAX or NaN, and before that it runs ~10% long. The lower bound catches some of the
// shortcuts the method takes on very non-uniform meshes (SHREC cup 22.off: vertex areas differ by
// 35000x, heat up to 0.38 short of the exact distance). The Dijkstra pass costs about a third of
// a heat query.
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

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
      : context_(geodesic_context(mesh, GeodesicMethod::heat)),
        mesh_(to_cgal_mesh(mesh, context_)),
        upper_bound_(make_dijkstra_backend(mesh)) {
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
    std::vector<double> out = upper_bound_->distances(sources);
    for (CgalMesh::Vertex_index v : mesh_.vertices()) {
      const double d = distance_[v];
      double& value = out[static_cast<std::size_t>(v)];
      if (!(d <= value)) continue;  // above the edge-path bound, or NaN: keep the bound
      double euclidean = std::numeric_limits<double>::infinity();
      for (VertexId s : sources)
        euclidean = std::min(euclidean, std::sqrt(CGAL::squared_distance(mesh_.point(v), mesh_.point(CgalMesh::Vertex_index(s)))));
      value = std::max(d, std::min(euclidean, value));
    }
    return out;
  }

 private:
  std::string context_;
  CgalMesh mesh_;
  CgalMesh::Property_map<CgalMesh::Vertex_index, double> distance_;
  std::unique_ptr<HeatMethod> heat_;
  std::unique_ptr<GeodesicSolver::Backend> upper_bound_;  // Dijkstra
};

}  // namespace

std::unique_ptr<GeodesicSolver::Backend> make_heat_backend(const TriangleMesh& mesh) {
  return std::make_unique<HeatBackend>(mesh);
}

}  // namespace sfx::detail
