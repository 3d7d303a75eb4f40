// GeodesicMethod::exact: CGAL Surface_mesh_shortest_path (exact polyhedral geodesics). The
// sequence tree is rebuilt for every query, so this is meant for small meshes and reference values.
#include <cmath>
#include <exception>

#include <CGAL/Surface_mesh_shortest_path.h>

#include "geodesic/backend.hpp"
#include "geodesic/cgal_mesh.hpp"

namespace sfx::detail {
namespace {

using ShortestPathTraits = CGAL::Surface_mesh_shortest_path_traits<CgalKernel, CgalMesh>;
using ShortestPath = CGAL::Surface_mesh_shortest_path<ShortestPathTraits>;

class ExactBackend final : public MeshGeodesicSolver::Backend {
 public:
  explicit ExactBackend(const TriangleMesh& mesh)
      : context_(geodesic_context(mesh, GeodesicMethod::exact)), mesh_(to_cgal_mesh(mesh, context_)), paths_(mesh_) {}

  std::vector<double> distances(const std::vector<VertexId>& sources) override {
    std::vector<double> out(mesh_.number_of_vertices());
    try {
      paths_.remove_all_source_points();
      for (VertexId s : sources) paths_.add_source_point(CgalMesh::Vertex_index(s));
      paths_.build_sequence_tree();
      for (CgalMesh::Vertex_index v : mesh_.vertices())
        out[static_cast<std::size_t>(v)] = paths_.shortest_distance_to_source_points(v).first;
    } catch (const std::exception& e) {
      throw MeshError(context_ + "the exact shortest-path computation failed (" + e.what() + ")");
    }
    for (std::size_t v = 0; v < out.size(); ++v)
      if (!std::isfinite(out[v]) || out[v] < 0)
        throw MeshError(context_ + "vertex " + std::to_string(v) +
                        " got no exact geodesic distance; the mesh is probably degenerate there");
    return out;
  }

 private:
  std::string context_;
  CgalMesh mesh_;
  ShortestPath paths_;
};

}  // namespace

std::unique_ptr<MeshGeodesicSolver::Backend> make_exact_backend(const TriangleMesh& mesh) {
  return std::make_unique<ExactBackend>(mesh);
}

}  // namespace sfx::detail
