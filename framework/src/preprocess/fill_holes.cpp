// `fill-holes`: every boundary loop within max_hole_edges and max_hole_diameter is triangulated
// (minimum-weight triangulation of the loop), refined to the density of its surround and, with
// `fair`, faired (a smooth patch solving a bi-/tri-Laplacian system: CGAL
// triangulate_refine_and_fair_hole). When fairing fails (singular system, e.g. a nearly flat or
// self-touching loop) the refined flat patch is kept and a note says so. Holes above the limits
// stay open and are listed in the notes, so that validation then names them.
#define CGAL_EIGEN3_ENABLED 1  // fairing's default sparse solver is Eigen (linked by libsfx)

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sfx/error.hpp>
#include <tuple>

#include "preprocess/cgal_soup.hpp"
#include "preprocess/steps.hpp"

namespace sfx::detail {

PolygonSoup fill_holes_soup(PolygonSoup soup, const Params& params, StepReport& report) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  const std::string context = step_context(soup, "fill-holes");
  require_mesh_soup(soup, context);
  PmpMesh mesh = soup_to_triangle_mesh(soup, context);
  const double diagonal = bbox_diagonal(soup.vertices);
  const auto max_edges = static_cast<std::size_t>(params.get_int("max_hole_edges"));
  const double max_diameter = params.get_real("max_hole_diameter") * diagonal;
  const bool fair = params.get_bool("fair");
  const auto continuity = static_cast<unsigned>(params.get_int("fairing_continuity"));
  const double density = params.get_real("density");

  std::vector<PmpMesh::Halfedge_index> loops;
  PMP::extract_boundary_cycles(mesh, std::back_inserter(loops));
  std::size_t filled = 0, left = 0, unfaired = 0, faces_added = 0, vertices_added = 0, largest_filled = 0;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const auto start = loops[i];
    std::size_t edges = 0;
    PmpKernel::Point_3 first = mesh.point(mesh.source(start));
    double lo[3] = {first.x(), first.y(), first.z()}, hi[3] = {first.x(), first.y(), first.z()};
    for (const auto h : CGAL::halfedges_around_face(start, mesh)) {
      ++edges;
      const auto& p = mesh.point(mesh.target(h));
      for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
    }
    const double loop_diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                           (hi[2] - lo[2]) * (hi[2] - lo[2]));
    if (edges > max_edges || loop_diagonal > max_diameter) {
      ++left;
      report.notes.push_back(
          "hole of " + std::to_string(edges) + " edges, diameter " +
          format_param_value(diagonal > 0 ? loop_diagonal / diagonal : 0.0) + " of the bounding-box diagonal, above " +
          (edges > max_edges ? "max_hole_edges=" + std::to_string(max_edges)
                             : "max_hole_diameter=" + format_param_value(params.get_real("max_hole_diameter"))) +
          ": left open");
      continue;
    }
    std::vector<PmpMesh::Face_index> new_faces;
    std::vector<PmpMesh::Vertex_index> new_vertices;
    bool ok = false;
    if (fair) {
      ok = std::get<0>(PMP::triangulate_refine_and_fair_hole(
          mesh, start, std::back_inserter(new_faces), std::back_inserter(new_vertices),
          PMP::parameters::fairing_continuity(continuity).density_control_factor(density)));
      if (!ok && !new_faces.empty()) {
        // The patch is in place, only fairing failed: keep the refined patch as it is.
        ok = true;
        ++unfaired;
        report.notes.push_back("hole of " + std::to_string(edges) + " edges filled but not faired (fairing failed)");
      }
    }
    if (!ok && new_faces.empty()) {
      new_vertices.clear();
      PMP::triangulate_and_refine_hole(mesh, start, std::back_inserter(new_faces), std::back_inserter(new_vertices),
                                       PMP::parameters::density_control_factor(density));
      ok = !new_faces.empty();
    }
    if (!ok) {
      ++left;
      report.notes.push_back("hole of " + std::to_string(edges) + " edges could not be triangulated: left open");
      continue;
    }
    ++filled;
    largest_filled = std::max(largest_filled, edges);
    faces_added += new_faces.size();
    vertices_added += new_vertices.size();
  }
  report.changes["holes_found"] = static_cast<double>(loops.size());
  report.changes["holes_filled"] = static_cast<double>(filled);
  report.changes["holes_left"] = static_cast<double>(left);
  report.changes["holes_not_faired"] = static_cast<double>(unfaired);
  report.changes["largest_hole_filled_edges"] = static_cast<double>(largest_filled);
  report.changes["faces_added"] = static_cast<double>(faces_added);
  report.changes["vertices_added"] = static_cast<double>(vertices_added);
  return cgal_to_soup(mesh, soup.source);
}

}  // namespace sfx::detail
