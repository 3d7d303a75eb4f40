// Minimal enclosing sphere (CGAL Bounding_volumes) and the box face ordering. The CGAL oriented
// bounding box lives in bounding_obb.cpp: it is the heavy part, and two units build in parallel.
#include <sfx/geometry/bounding.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include <CGAL/Min_sphere_of_spheres_d.h>
#include <CGAL/Min_sphere_of_spheres_d_traits_3.h>
#include <CGAL/Simple_cartesian.h>

#include <sfx/error.hpp>

#include "geometry/point_checks.hpp"

namespace sfx {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;

}  // namespace

Sphere minimal_enclosing_sphere(const std::vector<Vec3>& points) {
  detail::require_finite(points, "minimal_enclosing_sphere");
  // Points are spheres of radius 0; Tag_true lets the double result be read directly.
  using Traits = CGAL::Min_sphere_of_spheres_d_traits_3<Kernel, double, CGAL::Tag_true>;
  std::vector<Traits::Sphere> spheres;
  spheres.reserve(points.size());
  for (const Vec3& p : points) spheres.emplace_back(Point(p.x, p.y, p.z), 0.0);
  CGAL::Min_sphere_of_spheres_d<Traits> ms(spheres.begin(), spheres.end());
  Sphere result;
  auto c = ms.center_cartesian_begin();
  result.center = Vec3{c[0], c[1], c[2]};
  result.radius = ms.radius();
  return result;
}

std::array<Vec3, 6> OrientedBox::face_centers_by_area() const {
  // The two faces orthogonal to axis i have area 4 * h_j * h_k.
  std::array<double, 3> area;
  for (int i = 0; i < 3; ++i) area[i] = 4.0 * half_extents[(i + 1) % 3] * half_extents[(i + 2) % 3];
  std::array<int, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return area[a] < area[b]; });
  std::array<Vec3, 6> centers;
  for (int k = 0; k < 3; ++k) {
    const int i = order[k];
    centers[2 * k] = center - axes[i] * half_extents[i];
    centers[2 * k + 1] = center + axes[i] * half_extents[i];
  }
  return centers;
}

}  // namespace sfx
