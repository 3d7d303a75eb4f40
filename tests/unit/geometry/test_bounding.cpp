// Minimal enclosing sphere and oriented bounding box on shapes whose answer is known.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include <sfx/error.hpp>
#include <sfx/geometry/bounding.hpp>
#include <sfx/synth/synth.hpp>

using sfx::Vec3;

namespace {

const double kPi = std::acos(-1.0);

// Evenly spread points on a sphere (Fibonacci lattice).
std::vector<Vec3> sphere_points(const Vec3& c, double r, int n) {
  std::vector<Vec3> pts;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double rho = std::sqrt(1.0 - z * z);
    pts.push_back(c + Vec3{rho * std::cos(golden * i), rho * std::sin(golden * i), z} * r);
  }
  return pts;
}

// Corners plus random points inside and on the faces of an axis-aligned box of half extents h.
std::vector<Vec3> box_points(const Vec3& h, int extra, unsigned seed) {
  std::vector<Vec3> pts;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) pts.push_back({sx * h.x, sy * h.y, sz * h.z});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < extra; ++i) {
    Vec3 p{u(rng) * h.x, u(rng) * h.y, u(rng) * h.z};
    if (i % 2 == 0) p.z = (i % 4 == 0 ? 1 : -1) * h.z;  // some on faces
    pts.push_back(p);
  }
  return pts;
}

// Rotation about a unit axis (Rodrigues).
Vec3 rotate(const Vec3& p, const Vec3& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return p * c + sfx::cross(axis, p) * s + axis * (sfx::dot(axis, p) * (1 - c));
}

std::array<double, 3> sorted_extents(const sfx::OrientedBox& b) {
  std::array<double, 3> e = b.half_extents;
  std::sort(e.begin(), e.end());
  return e;
}

bool contains(const sfx::OrientedBox& b, const Vec3& p, double eps) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(sfx::dot(p - b.center, b.axes[i])) > b.half_extents[i] + eps) return false;
  return true;
}

}  // namespace

TEST_CASE("minimal enclosing sphere of points on a sphere is that sphere", "[bounding]") {
  const Vec3 c{1.5, -2.0, 3.25};
  const auto pts = sphere_points(c, 2.5, 500);
  const sfx::Sphere s = sfx::minimal_enclosing_sphere(pts);
  CHECK(s.radius == Approx(2.5).epsilon(1e-9));
  CHECK(sfx::distance(s.center, c) < 1e-9);
}

TEST_CASE("minimal enclosing sphere ignores interior points and handles tiny sets", "[bounding]") {
  SECTION("two points: midpoint and half distance") {
    const sfx::Sphere s = sfx::minimal_enclosing_sphere({{0, 0, 0}, {2, 4, 4}});
    CHECK(s.radius == Approx(3.0));
    CHECK(sfx::distance(s.center, {1, 2, 2}) < 1e-12);
  }
  SECTION("one point: radius zero") {
    const sfx::Sphere s = sfx::minimal_enclosing_sphere({{7, 8, 9}});
    CHECK(s.radius == Approx(0.0).margin(1e-15));
    CHECK(sfx::distance(s.center, {7, 8, 9}) < 1e-12);
  }
  SECTION("obtuse triangle: the sphere is set by the longest side, not the circumcircle") {
    // Circumradius of this triangle is far larger than half the long side (= 5).
    const sfx::Sphere s = sfx::minimal_enclosing_sphere({{-5, 0, 0}, {5, 0, 0}, {0, 0.5, 0}});
    CHECK(s.radius == Approx(5.0));
    CHECK(sfx::distance(s.center, {0, 0, 0}) < 1e-12);
  }
  SECTION("interior points do not change the sphere") {
    auto pts = sphere_points({0, 0, 0}, 1.0, 200);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (int i = 0; i < 1000; ++i) pts.push_back({u(rng), u(rng), u(rng)});
    const sfx::Sphere s = sfx::minimal_enclosing_sphere(pts);
    CHECK(s.radius == Approx(1.0).epsilon(1e-9));
    CHECK(sfx::norm(s.center) < 1e-9);
  }
  SECTION("regular tetrahedron: circumsphere") {
    const double a = 1.0;
    const std::vector<Vec3> t{{a, a, a}, {a, -a, -a}, {-a, a, -a}, {-a, -a, a}};
    const sfx::Sphere s = sfx::minimal_enclosing_sphere(t);
    CHECK(s.radius == Approx(std::sqrt(3.0)));
    CHECK(sfx::norm(s.center) < 1e-12);
  }
}

TEST_CASE("bounding volumes refuse empty and non-finite point sets", "[bounding]") {
  CHECK_THROWS_AS(sfx::minimal_enclosing_sphere({}), sfx::Error);
  CHECK_THROWS_AS(sfx::oriented_bounding_box({}), sfx::Error);
  const std::vector<Vec3> bad{{0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}};
  CHECK_THROWS_WITH(sfx::minimal_enclosing_sphere(bad), Catch::Contains("point 2"));
  CHECK_THROWS_WITH(sfx::oriented_bounding_box(bad), Catch::Contains("non-finite"));
}

TEST_CASE("oriented bounding box of an axis-aligned box has its extents", "[bounding]") {
  const Vec3 h{3.0, 2.0, 0.5};
  const auto pts = box_points(h, 400, 11);
  const sfx::OrientedBox b = sfx::oriented_bounding_box(pts);
  const auto e = sorted_extents(b);
  CHECK(e[0] == Approx(0.5).epsilon(1e-6));
  CHECK(e[1] == Approx(2.0).epsilon(1e-6));
  CHECK(e[2] == Approx(3.0).epsilon(1e-6));
  CHECK(sfx::norm(b.center) < 1e-6);
  for (int i = 0; i < 3; ++i) {
    CHECK(sfx::norm(b.axes[i]) == Approx(1.0));
    for (int j = i + 1; j < 3; ++j) CHECK(std::abs(sfx::dot(b.axes[i], b.axes[j])) < 1e-12);
  }
  CHECK(sfx::dot(sfx::cross(b.axes[0], b.axes[1]), b.axes[2]) == Approx(1.0));
  for (const Vec3& p : pts) REQUIRE(contains(b, p, 1e-9));
}

TEST_CASE("oriented bounding box is invariant under rotation and translation", "[bounding]") {
  const Vec3 h{2.5, 1.0, 0.25};
  const Vec3 axis = Vec3{1, 2, 3} / sfx::norm(Vec3{1, 2, 3});
  const double angle = 0.7;
  const Vec3 shift{10, -4, 2};
  std::vector<Vec3> pts;
  for (const Vec3& p : box_points(h, 300, 5)) pts.push_back(rotate(p, axis, angle) + shift);
  const sfx::OrientedBox b = sfx::oriented_bounding_box(pts);
  const auto e = sorted_extents(b);
  CHECK(e[0] == Approx(0.25).epsilon(1e-6));
  CHECK(e[1] == Approx(1.0).epsilon(1e-6));
  CHECK(e[2] == Approx(2.5).epsilon(1e-6));
  CHECK(sfx::distance(b.center, shift) < 1e-6);
  // The longest box axis is the rotated x axis (up to sign).
  const int longest =
      static_cast<int>(std::max_element(b.half_extents.begin(), b.half_extents.end()) - b.half_extents.begin());
  CHECK(std::abs(sfx::dot(b.axes[longest], rotate({1, 0, 0}, axis, angle))) == Approx(1.0).epsilon(1e-6));
  for (const Vec3& p : pts) REQUIRE(contains(b, p, 1e-9));
}

TEST_CASE("oriented bounding box is never larger than the axis-aligned box", "[bounding]") {
  // A rotated elongated random cloud: the OBB must beat the AABB by a wide margin.
  std::mt19937 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  const Vec3 axis = Vec3{0, 1, 1} / std::sqrt(2.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < 2000; ++i) pts.push_back(rotate({4 * g(rng), g(rng), 0.2 * g(rng)}, axis, 0.9));
  const sfx::OrientedBox b = sfx::oriented_bounding_box(pts);
  Vec3 lo = pts[0], hi = pts[0];
  for (const Vec3& p : pts) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Vec3 d = hi - lo;
  const double obb_volume = 8 * b.half_extents[0] * b.half_extents[1] * b.half_extents[2];
  CHECK(obb_volume < 0.6 * d.x * d.y * d.z);
  for (const Vec3& p : pts) REQUIRE(contains(b, p, 1e-9));
}

TEST_CASE("oriented bounding box of fewer than four points", "[bounding]") {
  const sfx::OrientedBox b = sfx::oriented_bounding_box({{0, 0, 0}, {4, 0, 0}, {0, 2, 0}});
  for (const Vec3& p : {Vec3{0, 0, 0}, Vec3{4, 0, 0}, Vec3{0, 2, 0}}) CHECK(contains(b, p, 1e-12));
  const auto e = sorted_extents(b);
  CHECK(e[0] == Approx(0.0).margin(1e-12));  // flat: the triangle's plane
  const sfx::OrientedBox one = sfx::oriented_bounding_box({{1, 2, 3}});
  CHECK(sfx::distance(one.center, {1, 2, 3}) < 1e-12);
  CHECK(sorted_extents(one)[2] == Approx(0.0).margin(1e-12));
}

TEST_CASE("face centres are ordered by increasing face area, opposite faces paired", "[bounding]") {
  sfx::OrientedBox b;
  b.center = {1, 1, 1};
  b.axes = {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  b.half_extents = {1.0, 2.0, 3.0};
  // Face areas: normal x: 4*2*3 = 24, normal y: 4*1*3 = 12, normal z: 4*1*2 = 8.
  const auto f = b.face_centers_by_area();
  CHECK(sfx::distance(f[0], {1, 1, 1 - 3}) < 1e-15);
  CHECK(sfx::distance(f[1], {1, 1, 1 + 3}) < 1e-15);
  CHECK(sfx::distance(f[2], {1, 1 - 2, 1}) < 1e-15);
  CHECK(sfx::distance(f[3], {1, 1 + 2, 1}) < 1e-15);
  CHECK(sfx::distance(f[4], {1 - 1, 1, 1}) < 1e-15);
  CHECK(sfx::distance(f[5], {1 + 1, 1, 1}) < 1e-15);

  SECTION("ties are broken by axis index") {
    b.half_extents = {1.0, 1.0, 1.0};
    const auto g = b.face_centers_by_area();
    CHECK(sfx::distance(g[0], {0, 1, 1}) < 1e-15);
    CHECK(sfx::distance(g[2], {1, 0, 1}) < 1e-15);
    CHECK(sfx::distance(g[4], {1, 1, 0}) < 1e-15);
  }
  SECTION("on a computed box the pairs have increasing face area") {
    std::vector<Vec3> pts;
    for (const Vec3& p : box_points({0.5, 3.0, 1.5}, 100, 2)) pts.push_back(rotate(p, {0, 0, 1}, 0.3));
    const sfx::OrientedBox c = sfx::oriented_bounding_box(pts);
    const auto g = c.face_centers_by_area();
    // Distance between paired centres = the extent along the face normal: 1, 3, 6 (longest last).
    CHECK(sfx::distance(g[0], g[1]) == Approx(6.0).epsilon(1e-6));
    CHECK(sfx::distance(g[2], g[3]) == Approx(3.0).epsilon(1e-6));
    CHECK(sfx::distance(g[4], g[5]) == Approx(1.0).epsilon(1e-6));
  }
}

TEST_CASE("oriented bounding box of an articulated shape turns with it, to rounding, and ignores vertex order",
          "[bounding]") {
  // CGAL's optimizer alone found other local optima in other poses (SHREC human 1: box volumes
  // 0.486374 and 0.486309, face centres 0.37 apart); it now searches in the shape's own frame.
  const sfx::TriangleMesh shape = sfx::generate_shape("biped", 7, 6000);
  const sfx::OrientedBox ref = sfx::oriented_bounding_box(shape.vertices);
  const double volume = 8 * ref.half_extents[0] * ref.half_extents[1] * ref.half_extents[2];
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 6; ++trial) {
    const Vec3 axis = Vec3{g(rng), g(rng), g(rng)} / 1.0;
    const Vec3 k = axis / sfx::norm(axis);
    const double angle = 0.4 + trial;
    const Vec3 shift{trial * 1.5, -2.0, 0.5};
    std::vector<Vec3> pts;
    for (const Vec3& p : shape.vertices) pts.push_back(rotate(p, k, angle) + shift);
    if (trial % 2) std::reverse(pts.begin(), pts.end());
    const sfx::OrientedBox b = sfx::oriented_bounding_box(pts);
    INFO("trial " << trial);
    CHECK(8 * b.half_extents[0] * b.half_extents[1] * b.half_extents[2] == Approx(volume).epsilon(1e-12));
    CHECK(sfx::distance(b.center, rotate(ref.center, k, angle) + shift) < 1e-12);
    for (int i = 0; i < 3; ++i) {  // each axis turned with the shape (up to sign)
      double best = 0;
      for (int j = 0; j < 3; ++j) best = std::max(best, std::abs(sfx::dot(b.axes[j], rotate(ref.axes[i], k, angle))));
      CHECK(best == Approx(1.0).epsilon(1e-12));
    }
  }
}
