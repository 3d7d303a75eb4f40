// Internal: TriangleMesh -> CGAL::Surface_mesh with the same vertex numbering (vertex i of the
// TriangleMesh is Vertex_index(i)). Included only by the CGAL geodesic engines.
#pragma once

#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <sfx/error.hpp>
#include <sfx/mesh.hpp>

namespace sfx::detail {

using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<CgalKernel::Point_3>;

inline CgalMesh to_cgal_mesh(const TriangleMesh& mesh, const std::string& context) {
  CgalMesh out;
  out.reserve(static_cast<CgalMesh::size_type>(mesh.vertex_count()),
              static_cast<CgalMesh::size_type>(3 * mesh.face_count() / 2),
              static_cast<CgalMesh::size_type>(mesh.face_count()));
  for (const Vec3& p : mesh.vertices) out.add_vertex(CgalKernel::Point_3(p.x, p.y, p.z));
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const auto face =
        out.add_face(CgalMesh::Vertex_index(t[0]), CgalMesh::Vertex_index(t[1]), CgalMesh::Vertex_index(t[2]));
    if (face == CgalMesh::null_face())
      throw MeshError(context + "face " + std::to_string(f) + " (" + std::to_string(t[0]) + ", " +
                      std::to_string(t[1]) + ", " + std::to_string(t[2]) +
                      ") cannot be added: the mesh is not an oriented 2-manifold there; "
                      "validate and repair the mesh first");
  }
  return out;
}

}  // namespace sfx::detail
