// `simplify` (also the degradation of the same name): OpenMesh's quadric decimater (Garland-
// Heckbert error quadrics, no error bound) with collapses that flip a face normal by more than
// the default angle refused. Every collapse passes OpenMesh's link condition, so a closed
// 2-manifold stays a closed 2-manifold of the same genus.
#include <algorithm>
#include <cmath>

// OpenMesh's VectorT has a trivial default constructor (uninitialized, by design) that GCC 12
// flags in the property containers' push_back; the warning is about OpenMesh, not this file.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#pragma GCC diagnostic pop

#include <sfx/error.hpp>

#include "preprocess/steps.hpp"

namespace sfx::detail {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

}  // namespace

PolygonSoup simplify_soup(PolygonSoup soup, const Params& params, StepReport& report) {
  const std::string context = step_context(soup, "simplify");
  require_mesh_soup(soup, context);
  const TriangleMesh triangles = triangulate(soup);
  OmMesh mesh;
  std::vector<OmMesh::VertexHandle> handles;
  handles.reserve(triangles.vertices.size());
  for (const Vec3& p : triangles.vertices) handles.push_back(mesh.add_vertex(OmMesh::Point(p.x, p.y, p.z)));
  for (std::size_t f = 0; f < triangles.triangles.size(); ++f) {
    const Triangle& t = triangles.triangles[f];
    if (!mesh.add_face(handles[t[0]], handles[t[1]], handles[t[2]]).is_valid())
      throw MeshError(context + "face " + std::to_string(f) +
                      " cannot be added: the mesh is not an oriented 2-manifold there; put `orient` before "
                      "this step");
  }

  const std::size_t vertices = mesh.n_vertices();
  const auto target_faces = static_cast<std::size_t>(params.get_int("target_faces"));
  const auto target_vertices = static_cast<std::size_t>(
      std::max(4.0, std::round(params.get_real("vertex_fraction") * static_cast<double>(vertices))));

  mesh.request_face_normals();  // the normal-flip check needs them (else OpenMesh says so on stderr)
  mesh.update_face_normals();
  OpenMesh::Decimater::DecimaterT<OmMesh> decimater(mesh);
  OpenMesh::Decimater::ModQuadricT<OmMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OmMesh>::Handle flipping;
  decimater.add(quadric);
  decimater.add(flipping);
  decimater.module(quadric).unset_max_err();
  if (!decimater.initialize()) throw MeshError(context + "the OpenMesh decimater could not be initialized");
  const std::size_t collapses =
      target_faces > 0 ? decimater.decimate_to_faces(0, target_faces) : decimater.decimate_to(target_vertices);
  mesh.garbage_collection();

  PolygonSoup out;
  out.source = soup.source;
  out.vertices.reserve(mesh.n_vertices());
  for (const auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    out.vertices.push_back({p[0], p[1], p[2]});
  }
  out.faces.reserve(mesh.n_faces());
  for (const auto f : mesh.faces()) {
    std::vector<VertexId> face;
    for (const auto v : mesh.fv_range(f)) face.push_back(static_cast<VertexId>(v.idx()));
    out.faces.push_back(std::move(face));
  }
  report.changes["collapses"] = static_cast<double>(collapses);
  const std::size_t wanted = target_faces > 0 ? target_faces : target_vertices;
  const std::size_t reached = target_faces > 0 ? out.faces.size() : out.vertices.size();
  if (reached > wanted)
    report.notes.push_back("stopped at " + std::to_string(reached) + (target_faces > 0 ? " faces" : " vertices") +
                           " (target " + std::to_string(wanted) +
                           "): no further collapse keeps the surface a manifold without normal flips");
  return out;
}

}  // namespace sfx::detail
