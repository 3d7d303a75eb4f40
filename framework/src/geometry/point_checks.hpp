// Internal: input checks shared by the bounding-volume units.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <sfx/error.hpp>
#include <sfx/geometry.hpp>

namespace sfx::detail {

// Throws sfx::Error naming `what` for an empty set or a point with a NaN/inf coordinate: CGAL's
// bounding volumes would loop or return garbage on them.
inline void require_finite(const std::vector<Vec3>& points, const char* what) {
  if (points.empty()) throw Error(std::string(what) + ": the point set is empty");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error(std::string(what) + ": point " + std::to_string(i) + " has a non-finite coordinate");
  }
}

}  // namespace sfx::detail
