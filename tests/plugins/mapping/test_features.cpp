// Cap-likeness measure, protrusion tips and the curvature-geodesic distance f4.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include <sfx/error.hpp>
#include <sfx/geodesic/features.hpp>

#include "mapping_support.hpp"
#include "support/shapes.hpp"

using namespace sfx;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Two cones of half-angle `alpha` joined at their rims (radius 1 at z = 0), apexes on the z axis.
// `rings` rings per cone so the apex neighbourhood is finely resolved.
TriangleMesh bicone(double alpha, int slices, int rings) {
  const double h = 1.0 / std::tan(alpha);
  TriangleMesh m;
  m.vertices.push_back({0, 0, h});   // 0: top apex
  m.vertices.push_back({0, 0, -h});  // 1: bottom apex
  // ring i (1..rings on the top cone, then rings-1..1 on the bottom) at radius i/rings
  std::vector<std::pair<double, double>> profile;
  for (int i = 1; i <= rings; ++i) profile.push_back({double(i) / rings, h * (1 - double(i) / rings)});
  for (int i = rings - 1; i >= 1; --i) profile.push_back({double(i) / rings, -h * (1 - double(i) / rings)});
  for (const auto& [rho, z] : profile)
    for (int s = 0; s < slices; ++s) {
      const double t = 2 * kPi * s / slices;
      m.vertices.push_back({rho * std::cos(t), rho * std::sin(t), z});
    }
  auto at = [&](std::size_t ring, int s) { return VertexId(2 + ring * slices + (s % slices)); };
  for (int s = 0; s < slices; ++s) m.triangles.push_back({0, at(0, s), at(0, s + 1)});
  for (std::size_t i = 0; i + 1 < profile.size(); ++i)
    for (int s = 0; s < slices; ++s) {
      m.triangles.push_back({at(i, s), at(i + 1, s), at(i + 1, s + 1)});
      m.triangles.push_back({at(i, s), at(i + 1, s + 1), at(i, s + 1)});
    }
  const std::size_t last = profile.size() - 1;
  for (int s = 0; s < slices; ++s) m.triangles.push_back({1, at(last, s + 1), at(last, s)});
  m.source = "bicone";
  return m;
}

// Expected cap at the pole of a capsule of radius rho (r > rho * sqrt 2): the ball holds the
// hemisphere and sqrt(r^2 - rho^2) - rho of cylinder: area 2 pi rho sqrt(r^2 - rho^2).
double capsule_tip_cap(double rho, double r) { return 1 - 2 * rho * std::sqrt(r * r - rho * rho) / (r * r); }

}  // namespace

TEST_CASE("cap-likeness vanishes on a sphere (Archimedes: a ball cuts area pi r^2)", "[features]") {
  const TriangleMesh sphere = sfx::testing::icosphere(4);
  for (double r : {0.2, 0.5, 1.0}) {
    const std::vector<double> cap = protrusion_measure(sphere, r);
    INFO("scale " << r << ": max cap " << *std::max_element(cap.begin(), cap.end()));
    CHECK(*std::max_element(cap.begin(), cap.end()) < 0.05);  // discretization only; tips need >= 0.3
  }
}

TEST_CASE("cap-likeness at a cone apex is 1 - sin(alpha)", "[features]") {
  for (double alpha : {0.25, 0.4, 0.7}) {
    const TriangleMesh cone = bicone(alpha, 96, 40);
    const std::vector<double> cap = protrusion_measure(cone, 0.5);
    INFO("alpha " << alpha);
    CHECK(cap[0] == Approx(1 - std::sin(alpha)).margin(0.01));
    CHECK(cap[1] == Approx(1 - std::sin(alpha)).margin(0.01));
  }
}

TEST_CASE("cap-likeness of a thin tube: high at the tips, zero along the body", "[features]") {
  const double rho = 0.05, r = 0.3;
  const TriangleMesh tube = sfx::testing::capsule(rho, 1.5, 48, 16, 60);
  const std::vector<double> cap = protrusion_measure(tube, r);
  double tip = 0;
  for (std::size_t v = 0; v < tube.vertex_count(); ++v) {
    const Vec3& p = tube.vertices[v];
    if (std::abs(p.z) < 0.75 - r) CHECK(cap[v] == 0.0);  // the ball cuts an annulus: chi = 0
    if (p.z > 0.75 + rho - 1e-9) tip = cap[v];
  }
  CHECK(tip == Approx(capsule_tip_cap(rho, r)).margin(0.02));
  // The tip is the maximum: the measure falls off moving down the tube.
  CHECK(*std::max_element(cap.begin(), cap.end()) == Approx(tip).margin(1e-12));
}

namespace {

// The k arm tips of a renormalized star lie in the xy plane at angles 2 pi i / k, on the unit sphere.
void check_star_tips(const TriangleMesh& star, int k, const ProtrusionTips& tips) {
  CHECK_FALSE(tips.fallback);
  REQUIRE(tips.vertices.size() == static_cast<std::size_t>(k));
  std::vector<int> hit(k, 0);
  for (VertexId v : tips.vertices) {
    const Vec3& p = star.vertices[v];
    const double angle = std::atan2(p.y, p.x);
    const int arm = static_cast<int>(std::lround(angle / (2 * kPi / k) + k)) % k;
    const Vec3 expected(std::cos(2 * kPi * arm / k), std::sin(2 * kPi * arm / k), 0);
    CHECK(distance(p, expected) < 0.05);
    ++hit[arm];
  }
  CHECK(std::count(hit.begin(), hit.end(), 1) == k);
}

}  // namespace

TEST_CASE("protrusion tips of a star with k arms are its k arm tips", "[features]") {
  for (int k : {3, 5, 8}) {
    INFO(k << " arms");
    SECTION("thin arms, default scale 0.3 and threshold 0.3") {
      // arm radius 0.12 of 1.62: 0.074 after normalization, cap at a tip ~ 0.52
      const TriangleMesh star = sfx::testing::renormalize(sfx::testing::star(k, 0.03, 0.5, 0.12, 1.5));
      check_star_tips(star, k, protrusion_tips(star, 0.3, 0.3));
    }
    SECTION("fat arms need a larger scale") {
      // arm radius 0.2 of 1.7: 0.118 after normalization; at r = 0.5 cap at a tip ~ 0.54
      const TriangleMesh star = sfx::testing::renormalize(sfx::testing::star(k, 0.04));
      check_star_tips(star, k, protrusion_tips(star, 0.5, 0.4));
      // at r = 0.3 the same tips only reach cap ~ 0.28
      CHECK(protrusion_tips(star, 0.3, 0.4).fallback);
    }
  }
}

TEST_CASE("protrusion tips fall back to one point when nothing is cap-like", "[features]") {
  const TriangleMesh sphere = sfx::testing::icosphere(4);
  const ProtrusionTips tips = protrusion_tips(sphere, 0.3, 0.3);
  CHECK(tips.fallback);
  REQUIRE(tips.vertices.size() == 1);
  // Its cap is (up to the sampling of the centres) the largest on the sphere, and tiny.
  const std::vector<double> cap = protrusion_measure(sphere, 0.3);
  CHECK(tips.measure[tips.vertices[0]] == cap[tips.vertices[0]]);
  CHECK(cap[tips.vertices[0]] < 0.05);
}

TEST_CASE("protrusion parameters are checked", "[features]") {
  const TriangleMesh sphere = sfx::testing::icosphere(1);
  CHECK_THROWS_WITH(protrusion_measure(sphere, 0.0), Catch::Contains("'scale' must be a positive length"));
  CHECK_THROWS_WITH(protrusion_tips(sphere, 0.3, 0.0), Catch::Contains("'threshold' must lie in (0, 1]"));
  CHECK_THROWS_AS(protrusion_tips(sphere, 0.3, 1.5), ConfigError);
}

TEST_CASE("curvature-geodesic distance on a capsule is minus the distance to the nearer pole", "[features][f4]") {
  // Radius 0.1, body length 1.6: z spans [-0.9, 0.9] before normalization.
  const TriangleMesh capsule = sfx::testing::renormalize(sfx::testing::capsule(0.1, 1.6, 48, 12, 64));
  const double s = 1 / 0.9;  // normalization scale
  for (auto method : {GeodesicMethod::heat, GeodesicMethod::exact}) {
    ProtrusionTips tips;
    const ScalarField f = curvature_geodesic_distance(capsule, 0.5, 0.4, method, &tips);
    REQUIRE(tips.vertices.size() == 2);
    CHECK(capsule.vertices[tips.vertices[0]].z * capsule.vertices[tips.vertices[1]].z < 0);
    for (VertexId t : tips.vertices) CHECK(std::abs(capsule.vertices[t].z) > 0.999);
    CHECK(*std::max_element(f.values.begin(), f.values.end()) == 0.0);
    // From a pole to the waist: a quarter meridian of the cap plus half the body.
    const double waist = s * (kPi / 2 * 0.1 + 0.8);
    for (std::size_t v = 0; v < capsule.vertex_count(); ++v)
      if (std::abs(capsule.vertices[v].z) < 1e-9) {
        INFO(to_string(method) << " vertex " << v);
        CHECK(f[v] == Approx(-waist).epsilon(method == GeodesicMethod::heat ? 0.03 : 2e-3));
      }
  }
}
