// `remesh`: CGAL's isotropic remeshing (split long / collapse short edges, flip to even valences,
// tangential relaxation, projection back onto the input) to a uniform edge length L: the given
// fraction of the bounding-box diagonal, else the length whose equilateral triangles tile the
// area with target_faces faces (F ~ area / (sqrt(3)/4 L^2)), else the current mean edge length.
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <sfx/error.hpp>

#include "preprocess/cgal_soup.hpp"
#include "preprocess/steps.hpp"

namespace sfx::detail {

PolygonSoup remesh_soup(PolygonSoup soup, const Params& params, StepReport& report) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  const std::string context = step_context(soup, "remesh");
  require_mesh_soup(soup, context);
  PmpMesh mesh = soup_to_triangle_mesh(soup, context);
  const double diagonal = bbox_diagonal(soup.vertices);
  double length = params.get_real("target_edge_length") * diagonal;
  const auto target_faces = params.get_int("target_faces");
  if (length <= 0 && target_faces > 0) {
    const double area = PMP::area(mesh);
    length = std::sqrt(4.0 * area / (std::sqrt(3.0) * static_cast<double>(target_faces)));
  }
  if (length <= 0) {
    double sum = 0;
    for (const auto e : mesh.edges()) sum += PMP::edge_length(mesh.halfedge(e), mesh);
    length = mesh.number_of_edges() ? sum / static_cast<double>(mesh.number_of_edges()) : 0;
  }
  if (!(length > 0)) throw MeshError(context + "the mesh has no extent (all edges have zero length)");
  // A tiny length would make CGAL split without bound (1e-9 of the diagonal ran out of 24 GB).
  const double expected_faces = PMP::area(mesh) / (std::sqrt(3.0) / 4 * length * length);
  if (!(expected_faces <= static_cast<double>(kMaxRemeshFaces))) {
    char numbers[96];
    std::snprintf(numbers, sizeof numbers, "an edge length of %.3g would give about %.3g faces", length,
                  expected_faces);
    throw ConfigError(context + numbers + ", more than the " + std::to_string(kMaxRemeshFaces) +
                      " allowed; choose a longer target_edge_length or a smaller target_faces");
  }
  PMP::isotropic_remeshing(mesh.faces(), length, mesh,
                           PMP::parameters::number_of_iterations(static_cast<unsigned>(params.get_int("iterations")))
                               .protect_constraints(false));
  mesh.collect_garbage();
  report.changes["target_edge_length"] = length;
  return cgal_to_soup(mesh, soup.source);
}

}  // namespace sfx::detail
