// Skeleton-based implicit solids for the shape generator: a few primitives (tapered capsules,
// ellipsoids, torus arcs, rounded boxes and cylinders), smoothly united and then smoothly cut.
// value(p) < 0 inside, > 0 outside; the surface is value(p) = 0. The primitives are (near-)signed
// distances, so blend radii and gaps are lengths in the shape's own units.
#pragma once

#include <vector>

#include <sfx/geometry.hpp>

namespace sfx::synth {

// Orthonormal frame: local coordinates of p are (dot(p - origin, u), dot(.., v), dot(.., w)).
struct Frame {
  Vec3 origin{0, 0, 0};
  Vec3 u{1, 0, 0}, v{0, 1, 0}, w{0, 0, 1};

  Vec3 local(const Vec3& p) const {
    const Vec3 d = p - origin;
    return {dot(d, u), dot(d, v), dot(d, w)};
  }
  Vec3 global(const Vec3& q) const { return origin + u * q.x + v * q.y + w * q.z; }
  Frame at(const Vec3& o) const { return {o, u, v, w}; }
  // A frame whose w is `axis` (normalized) and whose u is as close as possible to `toward`.
  static Frame oriented(const Vec3& origin, const Vec3& axis, const Vec3& toward = {1, 0, 0});
};

enum class PrimitiveKind { capsule, ellipsoid, torus, box, cylinder };

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::capsule;
  Frame frame;                          // all kinds except capsule
  Vec3 a, b;                            // capsule: segment ends
  double ra = 0, rb = 0;                // capsule: radii at a and b
  Vec3 size;                            // ellipsoid: semi-axes; box: half extents; torus: ring semi-axes along
                                        // u and v, tube radius; cylinder: radius, half height along w, unused
  double rounding = 0;                  // box, cylinder: edge radius (inside `size`)
  double arc = 3.14159265358979323846;  // torus: half-angle of the arc around +u (pi = closed ring)
  double blend = 0;                     // radius of the smooth union (or cut) with what came before

  double value(const Vec3& p) const;
  double area() const;  // rough surface area (sets the mesh resolution)
  void extend_bounds(Vec3& lo, Vec3& hi) const;
  // Points well inside the primitive, from which surface seeds are searched.
  void anchors(std::vector<Vec3>& out) const;
};

Primitive capsule(const Vec3& a, const Vec3& b, double ra, double rb, double blend);
Primitive ellipsoid(const Frame& frame, const Vec3& semi_axes, double blend);
Primitive sphere(const Vec3& center, double radius, double blend);
// Ring in the frame's uv plane with semi-axes (ring_u, ring_v), tube radius `tube`; `arc` is the
// half-angle kept around +u (pi for a closed ring), the arc's ends are round.
Primitive torus(const Frame& frame, double ring_u, double ring_v, double tube, double arc, double blend);
Primitive rounded_box(const Frame& frame, const Vec3& half_extents, double rounding, double blend);
// Axis w, centred on the frame's origin.
Primitive rounded_cylinder(const Frame& frame, double radius, double half_height, double rounding, double blend);

struct Field {
  std::vector<Primitive> solids;  // smooth union, in order
  std::vector<Primitive> cuts;    // then smoothly subtracted, in order

  double value(const Vec3& p) const;
  double area() const;
  // Axis-aligned bounds of the solids (cuts only remove material).
  void bounds(Vec3& lo, Vec3& hi) const;
  // Points on the surface near every solid (each primitive's anchors shot in 14 directions and
  // bisected to `tolerance`; none closer than `min_spacing` to another), so that the mesher
  // starts with every part of the shape sampled.
  std::vector<Vec3> surface_seeds(double tolerance, double min_spacing) const;
};

// Polynomial smooth minimum: equals min(a, b) when |a - b| >= k, lowers it by at most k / 4.
inline double smooth_min(double a, double b, double k) {
  if (k <= 0) return a < b ? a : b;
  const double d = a - b;
  const double h = (k - (d < 0 ? -d : d)) / k;
  const double m = a < b ? a : b;
  return h > 0 ? m - h * h * k * 0.25 : m;
}
inline double smooth_max(double a, double b, double k) { return -smooth_min(-a, -b, k); }

// Shortest distance between segments [p0, p1] and [q0, q1].
double segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

inline Vec3 normalized(const Vec3& v) {
  const double n = norm(v);
  return n > 0 ? v / n : Vec3{0, 0, 0};
}

}  // namespace sfx::synth
