#include "mapping_support.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <sfx/geometry/bounding.hpp>

namespace sfx::testing {

TriangleMesh renormalize(const TriangleMesh& mesh) {
  const Sphere s = minimal_enclosing_sphere(mesh.vertices);
  TriangleMesh out = mesh;
  for (Vec3& p : out.vertices) p = (p - s.center) / s.radius;
  out.normalization.center = s.center;
  out.normalization.scale = 1.0 / s.radius;
  return out;
}

TriangleMesh deformed(const TriangleMesh& mesh, double amount) {
  Vec3 lo = mesh.vertices.front(), hi = lo;
  for (const Vec3& p : mesh.vertices) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double extent = norm(hi - lo), a = amount * extent, k = 2.0 / extent;
  TriangleMesh out = mesh;
  for (Vec3& p : out.vertices) {
    const Vec3 q = p * k;
    p += Vec3(std::sin(1.3 * q.y + 0.4 * q.z + 0.7), std::sin(0.9 * q.z + 1.7 * q.x + 0.2),
              std::sin(1.1 * q.x + 0.6 * q.y + 1.9)) *
         a;
  }
  return out;
}

double great_circle(const Vec3& a, const Vec3& b) {
  const double r = norm(a);
  const double c = std::clamp(dot(a, b) / (r * norm(b)), -1.0, 1.0);
  return r * std::acos(c);
}

std::unique_ptr<MappingFunction> make_builtin_mapping(const std::string& name, const Params& overrides) {
  return builtin_plugins().make<MappingFunction>(name, overrides);
}

}  // namespace sfx::testing
