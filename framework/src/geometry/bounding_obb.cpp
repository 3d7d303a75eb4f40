// Minimal-volume oriented bounding box (CGAL Optimal_bounding_box, which pulls in Eigen and the
// convex hull; kept apart from bounding.cpp so the two compile in parallel).
#include <sfx/geometry/bounding.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>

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

// A frame fixed by the point set itself: its principal axes (by decreasing variance), each
// pointed where the third moment along it is positive (else towards the farthest point), made
// right-handed. CGAL's optimizer is a randomized search from the input frame and found different
// local optima for the same shape in different poses (up to 0.37 of face-centre movement on a
// SHREC human); handed the points in this frame it sees the same input whatever the pose.
// Shapes whose variances tie (a cube) keep a pose-dependent frame.
std::array<Vec3, 3> principal_frame(const std::vector<Vec3>& pts, Vec3& centroid) {
  centroid = Vec3{};
  for (const Vec3& p : pts) centroid += p;
  centroid = centroid / static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : pts) {
    const Eigen::Vector3d d(p.x - centroid.x, p.y - centroid.y, p.z - centroid.z);
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(cov);
  std::array<Vec3, 3> axes;
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d e = eigen.eigenvectors().col(2 - i);  // decreasing variance
    Vec3 a{e.x(), e.y(), e.z()};
    double skew = 0, far = 0, far_t = 0;
    for (const Vec3& p : pts) {
      const double t = dot(p - centroid, a);
      skew += t * t * t;
      if (std::abs(t) > far) far = std::abs(t), far_t = t;
    }
    if (skew < 0 || (skew == 0 && far_t < 0)) a = a * -1.0;
    axes[static_cast<std::size_t>(i)] = normalized(a);
  }
  axes[1] = normalized(axes[1] - axes[0] * dot(axes[1], axes[0]));
  axes[2] = cross(axes[0], axes[1]);
  return axes;
}

}  // namespace

OrientedBox oriented_bounding_box(const std::vector<Vec3>& points) {
  detail::require_finite(points, "oriented_bounding_box");
  if (points.size() < 4) return box_in_frame(points, small_set_frame(points));

  // The points in their principal frame, snapped to a grid of 2^-32 of their largest magnitude:
  // the optimizer's search is chaotic, and rounding-level differences between two poses (of the
  // frame, or of which nearly coplanar points the hull keeps) sent it to another optimum.
  // Snapped, two poses give the same bits except for a coordinate within rounding of a grid
  // line's midpoint. The optimizer then runs on their hull's vertices; thinning those (tried: 256
  // by a stride) made it 3-10x faster but broke rotation invariance, so all are kept, and the
  // framework computes one box per mesh (LazyMeshContext) instead.
  Vec3 centroid;
  const std::array<Vec3, 3> frame = principal_frame(points, centroid);
  std::vector<Vec3> local;
  local.reserve(points.size());
  double extent = 0;
  for (const Vec3& p : points) {
    const Vec3 d = p - centroid;
    local.push_back({dot(d, frame[0]), dot(d, frame[1]), dot(d, frame[2])});
    extent = std::max({extent, std::abs(local.back().x), std::abs(local.back().y), std::abs(local.back().z)});
  }
  const double step = extent > 0 ? std::ldexp(extent, -32) : 1.0;
  auto snap = [step](double v) { return std::round(v / step) * step; };
  std::vector<Point> pts;
  pts.reserve(local.size());
  for (const Vec3& q : local) pts.emplace_back(snap(q.x), snap(q.y), snap(q.z));
  std::vector<Point> canonical;
  CGAL::extreme_points_3(pts, std::back_inserter(canonical));
  if (canonical.size() < 4) canonical = pts;
  CGAL::Aff_transformation_3<Kernel> rotation;  // canonical frame -> box frame
  // A fixed seed: the optimizer is randomized, and cached results must be reproducible.
  CGAL::oriented_bounding_box(canonical, rotation, CGAL::parameters::random_seed(1).use_convex_hull(true));

  std::array<Vec3, 3> axes;
  for (int i = 0; i < 3; ++i) {
    // Row i of the rotation is a box axis in canonical coordinates; back to world coordinates.
    const Vec3 c{rotation.m(i, 0), rotation.m(i, 1), rotation.m(i, 2)};
    axes[i] = normalized(frame[0] * c.x + frame[1] * c.y + frame[2] * c.z);
  }
  // Re-orthonormalize against rounding and make the frame right-handed.
  axes[1] = normalized(axes[1] - axes[0] * dot(axes[1], axes[0]));
  axes[2] = cross(axes[0], axes[1]);
  return box_in_frame(points, axes);
}

}  // namespace sfx
