// Primitive distance fields and their smooth combination (see implicit.hpp).
#include "synth/implicit.hpp"

#include "synth/random.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sfx::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;

double clamp01(double t) { return t < 0 ? 0 : (t > 1 ? 1 : t); }

Vec3 vmin(const Vec3& a, const Vec3& b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
Vec3 vmax(const Vec3& a, const Vec3& b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }

void extend(Vec3& lo, Vec3& hi, const Vec3& c, double r) {
  lo = vmin(lo, c - Vec3{r, r, r});
  hi = vmax(hi, c + Vec3{r, r, r});
}

// Ramanujan's approximation of an ellipse's perimeter.
double ellipse_perimeter(double a, double b) { return kPi * (3 * (a + b) - std::sqrt((3 * a + b) * (a + 3 * b))); }

}  // namespace

Frame Frame::oriented(const Vec3& origin, const Vec3& axis, const Vec3& toward) {
  Frame f;
  f.origin = origin;
  f.w = normalized(axis);
  Vec3 u = toward - f.w * dot(toward, f.w);
  if (norm(u) < 1e-9) {
    // `toward` is parallel to the axis: take the coordinate axis least aligned with it.
    const Vec3 e = std::abs(f.w.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    u = e - f.w * dot(e, f.w);
  }
  f.u = normalized(u);
  f.v = cross(f.w, f.u);
  return f;
}

double Primitive::value(const Vec3& p) const {
  switch (kind) {
    case PrimitiveKind::capsule: {
      const Vec3 ab = b - a;
      const double len2 = dot(ab, ab);
      const double t = len2 > 0 ? clamp01(dot(p - a, ab) / len2) : 0.0;
      return norm(p - (a + ab * t)) - (ra + (rb - ra) * t);
    }
    case PrimitiveKind::ellipsoid: {
      // Bound-preserving approximation: k0 (k0 - 1) / k1 with k0 = |q/s|, k1 = |q/s^2|.
      const Vec3 q = frame.local(p);
      const Vec3 q1{q.x / size.x, q.y / size.y, q.z / size.z};
      const Vec3 q2{q1.x / size.x, q1.y / size.y, q1.z / size.z};
      const double k0 = norm(q1), k1 = norm(q2);
      if (k1 < 1e-300) return -std::min({size.x, size.y, size.z});
      return k0 * (k0 - 1) / k1;
    }
    case PrimitiveKind::torus: {
      const Vec3 q = frame.local(p);
      double phi = std::atan2(q.y / size.y, q.x / size.x);
      if (std::abs(phi) > arc) phi = std::copysign(arc, phi);
      const Vec3 e{size.x * std::cos(phi), size.y * std::sin(phi), 0};
      return norm(q - e) - size.z;
    }
    case PrimitiveKind::box: {
      const Vec3 q = frame.local(p);
      const Vec3 d{std::abs(q.x) - (size.x - rounding), std::abs(q.y) - (size.y - rounding),
                   std::abs(q.z) - (size.z - rounding)};
      const double outside = norm(vmax(d, Vec3{0, 0, 0}));
      const double inside = std::min(std::max({d.x, d.y, d.z}), 0.0);
      return outside + inside - rounding;
    }
    case PrimitiveKind::cylinder: {
      const Vec3 q = frame.local(p);
      const double dr = std::sqrt(q.x * q.x + q.y * q.y) - (size.x - rounding);
      const double dh = std::abs(q.z) - (size.y - rounding);
      const double outside = std::sqrt(std::max(dr, 0.0) * std::max(dr, 0.0) + std::max(dh, 0.0) * std::max(dh, 0.0));
      return std::min(std::max(dr, dh), 0.0) + outside - rounding;
    }
  }
  return std::numeric_limits<double>::infinity();
}

double Primitive::area() const {
  switch (kind) {
    case PrimitiveKind::capsule: {
      const double len = norm(b - a);
      return kPi * (ra + rb) * std::sqrt(len * len + (ra - rb) * (ra - rb)) + 2 * kPi * (ra * ra + rb * rb);
    }
    case PrimitiveKind::ellipsoid: {
      const double p = 1.6075;  // Thomsen's formula, within about 1%
      const double ap = std::pow(size.x, p), bp = std::pow(size.y, p), cp = std::pow(size.z, p);
      return 4 * kPi * std::pow((ap * bp + ap * cp + bp * cp) / 3, 1 / p);
    }
    case PrimitiveKind::torus:
      return ellipse_perimeter(size.x, size.y) * (arc / kPi) * 2 * kPi * size.z +
             (arc < kPi ? 4 * kPi * size.z * size.z : 0.0);
    case PrimitiveKind::box:
      return 8 * (size.x * size.y + size.y * size.z + size.z * size.x);
    case PrimitiveKind::cylinder:
      return 4 * kPi * size.x * size.y + 2 * kPi * size.x * size.x;
  }
  return 0;
}

void Primitive::extend_bounds(Vec3& lo, Vec3& hi) const {
  switch (kind) {
    case PrimitiveKind::capsule:
      extend(lo, hi, a, ra);
      extend(lo, hi, b, rb);
      return;
    case PrimitiveKind::ellipsoid:
      extend(lo, hi, frame.origin, std::max({size.x, size.y, size.z}));
      return;
    case PrimitiveKind::torus:
      extend(lo, hi, frame.origin, std::max(size.x, size.y) + size.z);
      return;
    case PrimitiveKind::box:
      extend(lo, hi, frame.origin, norm(size));
      return;
    case PrimitiveKind::cylinder:
      extend(lo, hi, frame.origin, std::hypot(size.x, size.y));
      return;
  }
}

void Primitive::anchors(std::vector<Vec3>& out) const {
  switch (kind) {
    case PrimitiveKind::capsule:
      for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) out.push_back(a + (b - a) * t);
      return;
    case PrimitiveKind::ellipsoid:
      out.push_back(frame.origin);
      for (double s : {-0.5, 0.5})
        for (const Vec3& q : {Vec3{s * size.x, 0, 0}, Vec3{0, s * size.y, 0}, Vec3{0, 0, s * size.z}})
          out.push_back(frame.global(q));
      return;
    case PrimitiveKind::torus: {
      const int n = 8;
      for (int i = 0; i < n; ++i) {
        const double phi = arc < kPi ? -arc + 2 * arc * i / (n - 1) : 2 * kPi * i / n;
        out.push_back(frame.global({size.x * std::cos(phi), size.y * std::sin(phi), 0}));
      }
      return;
    }
    case PrimitiveKind::box:
      out.push_back(frame.origin);
      for (double sx : {-0.5, 0.5})
        for (double sy : {-0.5, 0.5})
          for (double sz : {-0.5, 0.5}) out.push_back(frame.global({sx * size.x, sy * size.y, sz * size.z}));
      return;
    case PrimitiveKind::cylinder:
      out.push_back(frame.origin);
      out.push_back(frame.global({0, 0, 0.5 * size.y}));
      out.push_back(frame.global({0, 0, -0.5 * size.y}));
      for (double s : {-0.6, 0.6}) {
        out.push_back(frame.global({s * size.x, 0, 0}));
        out.push_back(frame.global({0, s * size.x, 0}));
      }
      return;
  }
}

Primitive capsule(const Vec3& a, const Vec3& b, double ra, double rb, double blend) {
  Primitive p;
  p.kind = PrimitiveKind::capsule;
  p.a = a;
  p.b = b;
  p.ra = ra;
  p.rb = rb;
  p.blend = blend;
  return p;
}

Primitive ellipsoid(const Frame& frame, const Vec3& semi_axes, double blend) {
  Primitive p;
  p.kind = PrimitiveKind::ellipsoid;
  p.frame = frame;
  p.size = semi_axes;
  p.blend = blend;
  return p;
}

Primitive sphere(const Vec3& center, double radius, double blend) {
  Frame f;
  f.origin = center;
  return ellipsoid(f, {radius, radius, radius}, blend);
}

Primitive torus(const Frame& frame, double ring_u, double ring_v, double tube, double arc, double blend) {
  Primitive p;
  p.kind = PrimitiveKind::torus;
  p.frame = frame;
  p.size = {ring_u, ring_v, tube};
  p.arc = std::min(arc, kPi);
  p.blend = blend;
  return p;
}

Primitive rounded_box(const Frame& frame, const Vec3& half_extents, double rounding, double blend) {
  Primitive p;
  p.kind = PrimitiveKind::box;
  p.frame = frame;
  p.size = half_extents;
  p.rounding = rounding;
  p.blend = blend;
  return p;
}

Primitive rounded_cylinder(const Frame& frame, double radius, double half_height, double rounding, double blend) {
  Primitive p;
  p.kind = PrimitiveKind::cylinder;
  p.frame = frame;
  p.size = {radius, half_height, 0};
  p.rounding = rounding;
  p.blend = blend;
  return p;
}

double Field::value(const Vec3& p) const {
  double v = std::numeric_limits<double>::infinity();
  bool first = true;
  for (const Primitive& s : solids) {
    v = first ? s.value(p) : smooth_min(v, s.value(p), s.blend);
    first = false;
  }
  for (const Primitive& c : cuts) v = smooth_max(v, -c.value(p), c.blend);
  return v;
}

double Field::area() const {
  double a = 0;
  for (const Primitive& s : solids) a += s.area();
  // A cut adds the part of its surface that lies inside the solid; about half of it, typically.
  for (const Primitive& c : cuts) a += 0.5 * c.area();
  return a;
}

void Field::bounds(Vec3& lo, Vec3& hi) const {
  const double inf = std::numeric_limits<double>::infinity();
  lo = {inf, inf, inf};
  hi = {-inf, -inf, -inf};
  for (const Primitive& s : solids) s.extend_bounds(lo, hi);
}

std::vector<Vec3> Field::surface_seeds(double tolerance, double min_spacing) const {
  Vec3 lo, hi;
  bounds(lo, hi);
  const double reach = norm(hi - lo);
  const double step = reach / 128;
  // 14 directions spread over the sphere (Fibonacci lattice), turned differently for every
  // anchor: symmetric seed sets (the axis directions from a sphere's centre) would be exactly
  // cospherical, and the mesher cannot handle Voronoi edges of length zero.
  constexpr int kDirections = 14;
  std::vector<Vec3> lattice;
  for (int k = 0; k < kDirections; ++k) {
    const double z = 1 - (2 * k + 1) / double(kDirections);
    const double rho = std::sqrt(1 - z * z), phi = k * 2.399963229728653;  // golden angle
    lattice.push_back({rho * std::cos(phi), rho * std::sin(phi), z});
  }
  std::vector<Vec3> anchors;
  for (const Primitive& s : solids) s.anchors(anchors);
  std::vector<Vec3> seeds;
  const double spacing2 = min_spacing * min_spacing;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    const Vec3& o = anchors[i];
    if (!(value(o) < 0)) continue;  // inside a cut, or outside after blending
    Random turn(0x5eed0000u + i);
    const Vec3 axis = normalized({turn.uniform(-1, 1), turn.uniform(-1, 1), turn.uniform(-1, 1) + 1e-3});
    const double angle = turn.uniform(0, 2 * kPi), c = std::cos(angle), sn = std::sin(angle);
    for (const Vec3& e : lattice) {
      const Vec3 d = e * c + cross(axis, e) * sn + axis * (dot(axis, e) * (1 - c));
      // March to the first sign change, then bisect it.
      double t_in = 0, t_out = -1;
      for (double t = step; t <= reach; t += step) {
        if (value(o + d * t) >= 0) {
          t_out = t;
          break;
        }
        t_in = t;
      }
      if (t_out < 0) continue;
      while (t_out - t_in > tolerance) {
        const double mid = 0.5 * (t_in + t_out);
        (value(o + d * mid) < 0 ? t_in : t_out) = mid;
      }
      const Vec3 p = o + d * (0.5 * (t_in + t_out));
      const bool crowded = std::any_of(seeds.begin(), seeds.end(), [&](const Vec3& q) {
        const Vec3 gap = p - q;
        return dot(gap, gap) < spacing2;
      });
      if (!crowded) seeds.push_back(p);
    }
  }
  return seeds;
}

double segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // Minimize |p0 + s d1 - q0 - t d2| over s, t in [0, 1]: the unconstrained optimum in s, then
  // clamped, then t for that s, then s re-solved if t had to be clamped.
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
  const double eps = 1e-300;
  double s = 0, t = 0;
  if (a <= eps && e <= eps) return norm(r);
  if (a <= eps) {
    t = clamp01(f / e);
  } else {
    const double c = dot(d1, r);
    if (e <= eps) {
      s = clamp01(-c / a);
    } else {
      const double b = dot(d1, d2);
      const double denom = a * e - b * b;
      s = denom > 0 ? clamp01((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = clamp01(-c / a);
      } else if (t > 1) {
        t = 1;
        s = clamp01((b - c) / a);
      }
    }
  }
  return norm(p0 + d1 * s - (q0 + d2 * t));
}

}  // namespace sfx::synth
