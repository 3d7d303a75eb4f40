// `from-points`: an oriented point cloud -> closed surface by Poisson surface reconstruction
// (Kazhdan et al. 2006; CGAL's Delaunay-refinement variant: implicit function solved on a
// refined 3D Delaunay triangulation, then its zero level meshed by the surface mesher with
// criteria in units of the average point spacing). The reconstruction can contain small spurious
// shells; `keep_largest` keeps the largest connected component only.
#define CGAL_EIGEN3_ENABLED 1  // the Poisson solver's default sparse solver is Eigen (linked by libsfx)

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Random.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/poisson_surface_reconstruction.h>
#include <CGAL/property_map.h>

#include <cmath>
#include <sfx/error.hpp>
#include <utility>

#include "preprocess/cgal_soup.hpp"
#include "preprocess/steps.hpp"

namespace sfx::detail {

PolygonSoup points_to_surface(PolygonSoup soup, const Params& params, StepReport& report) {
  const std::string context = step_context(soup, "from-points");
  using Point = PmpKernel::Point_3;
  using Vector = PmpKernel::Vector_3;
  using Pwn = std::pair<Point, Vector>;
  std::vector<Pwn> points;
  points.reserve(soup.vertices.size());
  for (std::size_t i = 0; i < soup.vertices.size(); ++i) {
    const Vec3& p = soup.vertices[i];
    const Vec3& n = soup.normals[i];
    const double length = norm(n);
    const auto where = [&] {
      return "point " + std::to_string(i) +
             (i < soup.vertex_lines.size() ? " (line " + std::to_string(soup.vertex_lines[i]) + ")" : std::string());
    };
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(length))
      throw MeshError(context + where() + " has a non-finite coordinate or normal");
    if (!(length > 0)) throw MeshError(context + where() + " has a zero normal; Poisson needs oriented normals");
    points.emplace_back(Point(p.x, p.y, p.z), Vector(n.x / length, n.y / length, n.z / length));
  }
  if (points.size() < 10)
    throw MeshError(context + "only " + std::to_string(points.size()) + " points; at least 10 are needed");

  const auto neighbors = static_cast<unsigned>(params.get_int("spacing_neighbors"));
  const double spacing = CGAL::compute_average_spacing<CGAL::Sequential_tag>(
      points, neighbors, CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Pwn>()));
  if (!(spacing > 0))
    throw MeshError(context + "the points have zero average spacing (all " + std::to_string(neighbors) +
                    " nearest neighbours coincide); remove duplicate points");
  PmpMesh mesh;
  // The surface mesher draws its initial points from CGAL's default random generator, which is
  // seeded from the clock: a fixed seed for this call (the generator is thread-local, and the
  // previous state comes back afterwards) makes the result reproducible.
  struct SeedGuard {
    CGAL::Random saved = CGAL::get_default_random();
    SeedGuard() { CGAL::get_default_random() = CGAL::Random(0); }
    ~SeedGuard() { CGAL::get_default_random() = saved; }
  } seed_guard;
  const bool ok = CGAL::poisson_surface_reconstruction_delaunay(
      points.begin(), points.end(), CGAL::First_of_pair_property_map<Pwn>(), CGAL::Second_of_pair_property_map<Pwn>(),
      mesh, spacing, params.get_real("angle"), params.get_real("radius"), params.get_real("distance"));
  if (!ok || mesh.number_of_faces() == 0)
    throw MeshError(context + "Poisson reconstruction failed (" + std::to_string(points.size()) +
                    " points): the solver did not converge or the surface is empty; check that the normals are "
                    "oriented consistently (outward)");
  std::size_t dropped = 0;
  if (params.get_bool("keep_largest")) {
    dropped = CGAL::Polygon_mesh_processing::keep_largest_connected_components(mesh, 1);
    mesh.collect_garbage();
  }
  report.changes["points"] = static_cast<double>(points.size());
  report.changes["average_spacing"] = spacing;
  report.changes["components_dropped"] = static_cast<double>(dropped);
  PolygonSoup out = cgal_to_soup(mesh, soup.source);
  return out;
}

}  // namespace sfx::detail
