// Minimal-volume oriented bounding box (CGAL Optimal_bounding_box, which pulls in Eigen and the
// convex hull; kept apart from bounding.cpp so the two compile in parallel).
#include <sfx/bounding.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <CGAL/Aff_transformation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/optimal_bounding_box.h>

#include <sfx/error.hpp>

#include "geometry/point_checks.hpp"

namespace sfx {
namespace {

// Exact predicates: the convex hull inside the optimizer corrupts memory on nearly coplanar
// points with a non-robust kernel (seen on 17 SHREC meshes with Simple_cartesian).
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

Vec3 normalized(const Vec3& v) { return v / norm(v); }

// Any unit vector orthogonal to the unit vector u.
Vec3 orthogonal_unit(const Vec3& u) {
  const Vec3 helper = std::abs(u.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return normalized(cross(u, helper));
}

// The tightest box in a given orthonormal frame.
OrientedBox box_in_frame(const std::vector<Vec3>& points, const std::array<Vec3, 3>& axes) {
  std::array<double, 3> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (const Vec3& p : points) {
    for (int i = 0; i < 3; ++i) {
      const double t = dot(p, axes[i]);
      lo[i] = std::min(lo[i], t);
      hi[i] = std::max(hi[i], t);
    }
  }
  OrientedBox box;
  box.axes = axes;
  for (int i = 0; i < 3; ++i) {
    box.half_extents[i] = 0.5 * (hi[i] - lo[i]);
    box.center += axes[i] * (0.5 * (hi[i] + lo[i]));
  }
  return box;
}

// CGAL refuses fewer than four points; a frame spanned by the points themselves is optimal there.
std::array<Vec3, 3> small_set_frame(const std::vector<Vec3>& points) {
  Vec3 a{1, 0, 0};
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec3 d = points[i] - points[0];
    if (norm(d) > 0) {
      a = normalized(d);
      break;
    }
  }
  Vec3 b = orthogonal_unit(a);
  if (points.size() == 3) {
    const Vec3 n = cross(points[1] - points[0], points[2] - points[0]);
    if (norm(n) > 0) b = normalized(cross(normalized(n), a));
  }
  return {a, b, cross(a, b)};
}

}  // namespace

OrientedBox oriented_bounding_box(const std::vector<Vec3>& points) {
  detail::require_finite(points, "oriented_bounding_box");
  if (points.size() < 4) return box_in_frame(points, small_set_frame(points));

  std::vector<Point> pts;
  pts.reserve(points.size());
  for (const Vec3& p : points) pts.emplace_back(p.x, p.y, p.z);
  // The optimizer runs on the hull's vertices. Thinning them (tried: 256 by a stride) made it
  // 3-10x faster but broke rotation invariance of the box, so all are kept; the framework computes
  // one box per mesh (LazyMeshContext) instead.
  std::vector<Point> hull;
  CGAL::extreme_points_3(pts, std::back_inserter(hull));
  if (hull.size() < 4) hull = pts;
  CGAL::Aff_transformation_3<Kernel> rotation;  // world -> box frame
  // A fixed seed: the optimizer is randomized, and cached results must be reproducible.
  CGAL::oriented_bounding_box(hull, rotation, CGAL::parameters::random_seed(1).use_convex_hull(true));

  std::array<Vec3, 3> axes;
  for (int i = 0; i < 3; ++i)
    axes[i] = normalized(Vec3{rotation.m(i, 0), rotation.m(i, 1), rotation.m(i, 2)});
  // Re-orthonormalize against rounding and make the frame right-handed.
  axes[1] = normalized(axes[1] - axes[0] * dot(axes[1], axes[0]));
  axes[2] = cross(axes[0], axes[1]);
  return box_in_frame(points, axes);
}

}  // namespace sfx
