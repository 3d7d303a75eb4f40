// Measuring functions on hand-built skeletal graphs whose answers are computed by hand
// (the arithmetic is in the comments).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include <sfx/core/registry.hpp>
#include <sfx/error.hpp>
#include <sfx/region_measures.hpp>

#include "measuring_support.hpp"

using namespace sfx;
using Catch::Matchers::Contains;
using sfx::test::measure;

namespace {

BoundaryComponent make_arc(std::size_t level, NodeId lower, NodeId upper, std::vector<Vec3> polyline, double length,
                           Vec3 barycenter) {
  BoundaryComponent a;
  a.level = level;
  a.lower = lower;
  a.upper = upper;
  a.polyline = std::move(polyline);
  a.length = length;
  a.barycenter = barycenter;
  return a;
}

Region make_region(std::size_t interval, double area, Vec3 barycenter, double f_mean, std::vector<Vec3> vertices,
                   std::vector<ArcId> boundary) {
  Region r;
  r.interval = interval;
  r.area = area;
  r.barycenter = barycenter;
  r.f_mean = f_mean;
  r.vertices = std::move(vertices);
  r.boundary = std::move(boundary);
  return r;
}

// A "Y": a bottom cap R0 (minimum), a middle region R1 with one descending and two ascending
// contours, and two top caps R2, R3 (maxima).
//   a0 (R0 -> R1): the square (+-1, +-1, 0): length 8, centroid 0, flat cone = its area 4.
//   a1 (R1 -> R2): the skew quadrilateral (1,0,0) (0,1,1) (-1,0,0) (0,-1,1): 4 edges of length
//       sqrt3, centroid (0,0,1/2). The isometry (x,y,z) -> (-y,x,1-z) cycles the four cone
//       triangles, each with |cross((1,0,-1/2), (0,1,1/2))| / 2 = sqrt(1.5)/2: total sqrt6.
//   a2 (R1 -> R3): the 3-4-5 triangle (0,0,2) (3,0,2) (0,4,2): length 12, length-weighted
//       centroid (3*(1.5,0) + 5*(1.5,2) + 4*(0,2)) / 12 = (1, 1.5), inside: flat cone = area 6.
SkeletalGraph y_graph() {
  SkeletalGraph g;
  g.f_min = 0;
  g.f_max = 1;
  g.levels = {0.25, 0.75};
  g.arcs.push_back(make_arc(0, 0, 1, {{1, 1, 0}, {-1, 1, 0}, {-1, -1, 0}, {1, -1, 0}}, 8, {0, 0, 0}));
  g.arcs.push_back(make_arc(1, 1, 2, {{1, 0, 0}, {0, 1, 1}, {-1, 0, 0}, {0, -1, 1}}, 4 * std::sqrt(3.0), {0, 0, 0.5}));
  g.arcs.push_back(make_arc(1, 1, 3, {{0, 0, 2}, {3, 0, 2}, {0, 4, 2}}, 12, {1, 1.5, 2}));
  // R0: distances from (0,0,-1/2): 1/2 and four times sqrt(1+1+1/4) = 3/2; mean 6.5/5 = 1.3.
  g.nodes.push_back(
      make_region(0, 3.5, {0, 0, -0.5}, 0.1, {{0, 0, -1}, {1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}}, {0}));
  // R1: distances from (0,0,1): 2, 1, 4, 5 (a 3-4-5 offset); mean 3.
  g.nodes.push_back(make_region(1, 10, {0, 0, 1}, 0.5, {{0, 0, 3}, {1, 0, 1}, {0, 0, -3}, {0, 3, 5}}, {0, 1, 2}));
  // R2: one vertex at distance 2. R3: two vertices at distance 5.
  g.nodes.push_back(make_region(2, 1.25, {1, 2, 5}, 0.9, {{1, 2, 3}}, {1}));
  g.nodes.push_back(make_region(2, 2.5, {3, 4, 0}, 0.8, {{0, 0, 0}, {6, 8, 0}}, {2}));
  return g;
}

void require_values(const std::vector<double>& got, const std::vector<double>& want) {
  REQUIRE(got.size() == want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    INFO("node " << i);
    CHECK(got[i] == Approx(want[i]).margin(1e-12));
  }
}

}  // namespace

TEST_CASE("area is the region's area", "[measuring][hand]") {
  require_values(measure("area", y_graph()), {3.5, 10, 1.25, 2.5});
}

TEST_CASE("radius-min/max/avg are distances of the barycenter from the region's vertices", "[measuring][hand]") {
  const auto g = y_graph();
  require_values(measure("radius-min", g), {0.5, 1, 2, 5});
  require_values(measure("radius-max", g), {1.5, 5, 2, 5});
  require_values(measure("radius-avg", g), {1.3, 3, 2, 5});
}

TEST_CASE("minimum and maximum regions follow the outgoing directions", "[measuring][hand]") {
  const auto g = y_graph();
  CHECK(is_minimum_region(g, 0));
  CHECK_FALSE(is_maximum_region(g, 0));
  CHECK_FALSE(is_minimum_region(g, 1));
  CHECK_FALSE(is_maximum_region(g, 1));
  CHECK(is_maximum_region(g, 2));
  CHECK(is_maximum_region(g, 3));
  CHECK_FALSE(is_minimum_region(g, 3));
}

TEST_CASE("boundary lengths: B+ and B- sums, zero on minima and maxima", "[measuring][hand]") {
  const auto g = y_graph();
  // R1: B+ = {a1, a2}, B- = {a0}. The caps are extremal: zero by the paper's convention.
  require_values(measure("boundary-up-length", g), {0, 4 * std::sqrt(3.0) + 12, 0, 0});
  require_values(measure("boundary-down-length", g), {0, 8, 0, 0});
}

TEST_CASE("pseudo-cone areas: B+ and B- sums, zero on minima and maxima", "[measuring][hand]") {
  const auto g = y_graph();
  require_values(measure("cone-up-area", g), {0, std::sqrt(6.0) + 6, 0, 0});
  require_values(measure("cone-down-area", g), {0, 4, 0, 0});
}

TEST_CASE("pseudo_cone_area of a polyline with an apex off its plane", "[measuring][hand]") {
  // Square (+-1, +-1, 0), apex (0,0,h): four triangles of base 2 and slant height sqrt(1+h^2).
  const std::vector<Vec3> square = {{1, 1, 0}, {-1, 1, 0}, {-1, -1, 0}, {1, -1, 0}};
  for (double h : {0.0, 0.5, 3.0}) CHECK(pseudo_cone_area(square, {0, 0, h}) == Approx(4 * std::sqrt(1 + h * h)));
  CHECK(pseudo_cone_area({}, {0, 0, 0}) == 0);
}

TEST_CASE("the paper's convention zeroes B+ of a minimum even with several components", "[measuring][hand]") {
  // A "U" tube with f = height: the bottom region R0 has two ascending contours (both unit
  // squares of perimeter 4), so it is a minimum: B+(R0) counts as zero although it is all of
  // B(R0). The arms R1, R2 are maxima.
  SkeletalGraph g;
  g.levels = {0.5};
  const std::vector<Vec3> sq = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::vector<Vec3> sq2;
  for (auto p : sq) sq2.push_back(p + Vec3{5, 0, 0});
  g.arcs.push_back(make_arc(0, 0, 1, sq, 4, {0.5, 0.5, 0}));
  g.arcs.push_back(make_arc(0, 0, 2, sq2, 4, {5.5, 0.5, 0}));
  g.nodes.push_back(make_region(0, 1, {3, 0.5, -1}, 0.2, {{3, 0.5, -2}}, {0, 1}));
  g.nodes.push_back(make_region(1, 1, {0.5, 0.5, 1}, 0.7, {{0.5, 0.5, 2}}, {0}));
  g.nodes.push_back(make_region(1, 1, {5.5, 0.5, 1}, 0.7, {{5.5, 0.5, 2}}, {1}));
  CHECK(is_minimum_region(g, 0));
  require_values(measure("boundary-up-length", g), {0, 0, 0});
  require_values(measure("boundary-down-length", g), {0, 0, 0});
  require_values(measure("cone-up-area", g), {0, 0, 0});
  require_values(measure("cone-down-area", g), {0, 0, 0});

  // Turn R1 into a non-extremal region (an extra ascending contour above it, to R3): now its
  // B- (square a0) and B+ (a2) count, while R0 is still a minimum.
  g.arcs.push_back(make_arc(1, 1, 3, {{0, 0, 3}, {2, 0, 3}, {2, 2, 3}, {0, 2, 3}}, 8, {1, 1, 3}));
  g.nodes[1].boundary.push_back(2);
  g.nodes.push_back(make_region(2, 1, {1, 1, 4}, 0.9, {{1, 1, 5}}, {2}));
  require_values(measure("boundary-up-length", g), {0, 8, 0, 0});
  require_values(measure("boundary-down-length", g), {0, 4, 0, 0});
  require_values(measure("cone-up-area", g), {0, 4, 0, 0});
  require_values(measure("cone-down-area", g), {0, 1, 0, 0});
}

TEST_CASE("a single region without boundary (constant field) gives zero boundary measures", "[measuring][hand]") {
  SkeletalGraph g;
  g.nodes.push_back(make_region(0, 12.5, {0, 0, 0}, 0.3, {{1, 0, 0}, {0, 2, 0}}, {}));
  CHECK(is_minimum_region(g, 0));
  CHECK(is_maximum_region(g, 0));
  require_values(measure("area", g), {12.5});
  require_values(measure("radius-avg", g), {1.5});
  require_values(measure("mapping-value", g), {0.3});
  for (const char* name : {"boundary-up-length", "boundary-down-length", "cone-up-area", "cone-down-area"})
    require_values(measure(name, g), {0});
}

TEST_CASE("mapping-value is the region's mean of f", "[measuring][hand]") {
  require_values(measure("mapping-value", y_graph()), {0.1, 0.5, 0.9, 0.8});
}

TEST_CASE("face_pair_distances takes the nearer of two opposite face centres", "[measuring][hand]") {
  const auto g = y_graph();  // embeddings (0,0,-1/2), (0,0,1), (1,2,5), (3,4,0)
  const std::array<Vec3, 6> centers = {Vec3{0, 0, 3},  Vec3{0, 0, -3}, Vec3{0, 2, 0},
                                       Vec3{0, -2, 0}, Vec3{1, 0, 0},  Vec3{-1, 0, 0}};
  // Pair 1: |b - (0,0,+-3)|: 2.5, 2, sqrt(1+4+4)=3, sqrt(9+16+9)=sqrt34.
  require_values(face_pair_distances(g, centers, 1), {2.5, 2, 3, std::sqrt(34.0)});
  // Pair 2: |b - (0,+-2,0)|: sqrt(4.25), sqrt5, sqrt(1+0+25)=sqrt26, sqrt(9+4)=sqrt13.
  require_values(face_pair_distances(g, centers, 2),
                 {std::sqrt(4.25), std::sqrt(5.0), std::sqrt(26.0), std::sqrt(13.0)});
  // Pair 3: |b - (+-1,0,0)|: sqrt(1.25), sqrt2, sqrt(0+4+25)=sqrt29, sqrt(4+16)=sqrt20.
  require_values(face_pair_distances(g, centers, 3),
                 {std::sqrt(1.25), std::sqrt(2.0), std::sqrt(29.0), std::sqrt(20.0)});
  CHECK_THROWS_AS(face_pair_distances(g, centers, 0), Error);
  CHECK_THROWS_WITH(face_pair_distances(g, centers, 4), Contains("numbered 1 to 3"));
}

TEST_CASE("every graph-only measure returns one finite value per node", "[measuring][hand]") {
  const auto g = y_graph();
  for (const auto& name : sfx::test::graph_only_measures()) {
    INFO(name);
    const auto values = measure(name, g);
    REQUIRE(values.size() == g.node_count());
    for (double v : values) CHECK(std::isfinite(v));
  }
  SkeletalGraph empty;
  for (const auto& name : sfx::test::graph_only_measures()) CHECK(measure(name, empty).empty());
}

TEST_CASE("malformed graphs are refused with a message naming the element", "[measuring][errors]") {
  SECTION("arc to a missing node") {
    auto g = y_graph();
    g.arcs[2].upper = 7;
    CHECK_THROWS_AS(measure("boundary-up-length", g), DataError);
    CHECK_THROWS_WITH(measure("cone-down-area", g), Contains("arc 2") && Contains("only 4 nodes"));
  }
  SECTION("region listing an arc it is not an end of") {
    auto g = y_graph();
    g.nodes[3].boundary = {1};
    CHECK_THROWS_WITH(measure("boundary-down-length", g), Contains("node 3") && Contains("arc 1"));
  }
  SECTION("region listing a missing arc") {
    auto g = y_graph();
    g.nodes[1].boundary.push_back(9);
    CHECK_THROWS_WITH(measure("cone-up-area", g), Contains("node 1") && Contains("only 3 arcs"));
  }
  SECTION("arc missing from one end's boundary") {
    auto g = y_graph();
    g.nodes[2].boundary.clear();
    CHECK_THROWS_WITH(measure("boundary-up-length", g), Contains("arc 1") && Contains("expected once"));
  }
  SECTION("region without vertices has no radius") {
    auto g = y_graph();
    g.nodes[2].vertices.clear();
    CHECK_THROWS_AS(measure("radius-min", g), DataError);
    CHECK_THROWS_WITH(measure("radius-avg", g), Contains("node 2") && Contains("no vertices"));
  }
  SECTION("non-finite geometry is reported, not passed on") {
    auto g = y_graph();
    g.nodes[1].barycenter.x = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(measure("radius-max", g), Contains("node 1") && Contains("not finite"));
    g = y_graph();
    g.arcs[0].length = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(measure("boundary-down-length", g), Contains("node 1") && Contains("not finite"));
    g = y_graph();
    g.nodes[3].area = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(measure("area", g), Contains("node 3"));
  }
  SECTION("a node out of range for the extremum tests") { CHECK_THROWS_AS(is_minimum_region(y_graph(), 4), DataError); }
}

TEST_CASE("measuring plugin descriptors are complete", "[measuring][plugins]") {
  REQUIRE(sfx::test::all_measures().size() >= 12);  // the paper's eleven and mapping-value
  for (const auto& name : sfx::test::all_measures()) {
    INFO(name);
    const auto* d = sfx::test::find_plugin(PluginKind::measuring, name);
    REQUIRE(d != nullptr);
    CHECK_FALSE(d->summary.empty());
    CHECK(d->doc.find("nvarian") != std::string::npos);  // every doc states its invariances
    CHECK(d->params.empty());
    CHECK_NOTHROW(validate_descriptor(*d, "<static>"));
  }
}

TEST_CASE("geometric measures move with the graph: isometries keep them, scaling scales them",
          "[measuring][hand][invariance]") {
  // Every coordinate of the Y graph mapped by p -> s * Q p + t, Q a rotation composed with a
  // reflection (det -1): radii and stored lengths scale by s, pseudo-cone areas by s^2.
  const double s = 2.5;
  auto map = [s](const Vec3& p) {
    const double c = 0.6, k = 0.8;  // rotation by atan(4/3) about z, then the reflection z -> -z
    return Vec3{c * p.x - k * p.y, k * p.x + c * p.y, -p.z} * s + Vec3{4, -1, 7};
  };
  const auto g = y_graph();
  auto h = g;
  for (auto& r : h.nodes) {
    r.barycenter = map(r.barycenter);
    for (auto& v : r.vertices) v = map(v);
    r.area *= s * s;
  }
  for (auto& a : h.arcs) {
    a.barycenter = map(a.barycenter);
    for (auto& p : a.polyline) p = map(p);
    a.length *= s;
  }
  auto scaled = [](std::vector<double> v, double factor) {
    for (auto& x : v) x *= factor;
    return v;
  };
  // Which power of s each graph-only measure scales with; a new one must say here.
  const std::vector<std::string> lengths = {"radius-min", "radius-max", "radius-avg", "boundary-up-length",
                                            "boundary-down-length"};
  const std::vector<std::string> areas = {"cone-up-area", "cone-down-area", "area"};
  std::vector<std::string> covered = lengths;
  covered.insert(covered.end(), areas.begin(), areas.end());
  covered.push_back("mapping-value");
  std::sort(covered.begin(), covered.end());
  std::vector<std::string> all = sfx::test::graph_only_measures();
  std::sort(all.begin(), all.end());
  CHECK(covered == all);
  for (const auto& name : lengths) {
    INFO(name);
    require_values(measure(name, h), scaled(measure(name, g), s));
  }
  for (const auto& name : areas) {
    INFO(name);
    require_values(measure(name, h), scaled(measure(name, g), s * s));
  }
  require_values(measure("mapping-value", h), measure("mapping-value", g));
}
