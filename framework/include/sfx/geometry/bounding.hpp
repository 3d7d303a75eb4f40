// Bounding volumes used by normalization, mapping and measuring functions. CGAL stays in the .cpp.
#pragma once

#include <array>
#include <vector>

#include <sfx/geometry.hpp>
#include <sfx/mesh.hpp>

namespace sfx {

struct Sphere {
  Vec3 center;
  double radius = 0;
};

// The minimal enclosing sphere of a point set (CGAL, exact predicates). Throws sfx::Error on an
// empty set.
Sphere minimal_enclosing_sphere(const std::vector<Vec3>& points);

// A minimal-volume oriented bounding box (CGAL::oriented_bounding_box).
struct OrientedBox {
  Vec3 center;
  std::array<Vec3, 3> axes;            // orthonormal
  std::array<double, 3> half_extents;  // along each axis

  // Centres of the six faces ordered by increasing face area, so that (0,1), (2,3), (4,5) are
  // the pairs of opposite faces P1..P6 of paper §4.3. Ties are broken by axis index.
  std::array<Vec3, 6> face_centers_by_area() const;
};

OrientedBox oriented_bounding_box(const std::vector<Vec3>& points);

}  // namespace sfx
