// PolygonSoup <-> CGAL::Surface_mesh (see cgal_soup.hpp).
#include "preprocess/cgal_soup.hpp"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>

#include <sfx/error.hpp>

namespace sfx::detail {

PmpMesh soup_to_cgal(const PolygonSoup& soup, const std::string& context) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  if (!PMP::is_polygon_soup_a_polygon_mesh(soup.faces))
    throw MeshError(context +
                    "the faces do not form an oriented 2-manifold (non-manifold edges or vertices, "
                    "inconsistent orientation or degenerate faces); put `orient` before this step");
  std::vector<PmpKernel::Point_3> points;
  points.reserve(soup.vertices.size());
  for (const Vec3& p : soup.vertices) points.emplace_back(p.x, p.y, p.z);
  PmpMesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, soup.faces, mesh);
  return mesh;
}

PmpMesh soup_to_triangle_mesh(const PolygonSoup& soup, const std::string& context) {
  PmpMesh mesh = soup_to_cgal(soup, context);
  if (!CGAL::is_triangle_mesh(mesh)) CGAL::Polygon_mesh_processing::triangulate_faces(mesh);
  return mesh;
}

PolygonSoup cgal_to_soup(const PmpMesh& mesh, const std::string& source) {
  PolygonSoup soup;
  soup.source = source;
  std::vector<VertexId> index(mesh.num_vertices() + mesh.number_of_removed_vertices(), 0);
  soup.vertices.reserve(mesh.number_of_vertices());
  for (const auto v : mesh.vertices()) {
    index[v] = static_cast<VertexId>(soup.vertices.size());
    const auto& p = mesh.point(v);
    soup.vertices.push_back({p.x(), p.y(), p.z()});
  }
  soup.faces.reserve(mesh.number_of_faces());
  for (const auto f : mesh.faces()) {
    std::vector<VertexId> face;
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) face.push_back(index[v]);
    soup.faces.push_back(std::move(face));
  }
  return soup;
}

std::size_t border_edge_count(const PmpMesh& mesh) {
  std::size_t n = 0;
  for (const auto h : mesh.halfedges()) n += mesh.is_border(h);
  return n;
}

}  // namespace sfx::detail
