// `stitch`: merges pairs of boundary edges whose end points coincide (CGAL stitch_borders), e.g.
// the seams of patches modelled separately. Geometric coincidence is exact; `orient` merges
// near-coincident vertices first when the seams are only approximately closed.
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>

#include "preprocess/cgal_soup.hpp"
#include "preprocess/steps.hpp"

namespace sfx::detail {

PolygonSoup stitch_soup(PolygonSoup soup, const Params& /*params*/, StepReport& report) {
  const std::string context = step_context(soup, "stitch");
  require_mesh_soup(soup, context);
  PmpMesh mesh = soup_to_cgal(soup, context);
  const std::size_t borders_before = border_edge_count(mesh);
  const std::size_t stitched = CGAL::Polygon_mesh_processing::stitch_borders(mesh);
  mesh.collect_garbage();
  const std::size_t borders_after = border_edge_count(mesh);
  report.changes["edges_stitched"] = static_cast<double>(stitched);
  report.changes["boundary_edges_before"] = static_cast<double>(borders_before);
  report.changes["boundary_edges_after"] = static_cast<double>(borders_after);
  return cgal_to_soup(mesh, soup.source);
}

}  // namespace sfx::detail
