// Measuring functions on skeletal graphs built by sfx::build_skeletal_graph from analytic shapes
// whose answers are known in closed form, and their invariance under similarity transforms.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <sfx/graph/skeleton.hpp>
#include <sfx/mesh/mesh_io.hpp>
#include <sfx/region_measures.hpp>

#include "measuring_support.hpp"
#include "support/shapes.hpp"

using namespace sfx;
using sfx::test::measure;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The node of each interval, for graphs where every interval holds exactly one region.
std::map<std::size_t, NodeId> node_by_interval(const SkeletalGraph& g) {
  std::map<std::size_t, NodeId> out;
  for (NodeId n = 0; n < g.node_count(); ++n) {
    REQUIRE(out.count(g.nodes[n].interval) == 0);
    out[g.nodes[n].interval] = n;
  }
  REQUIRE(out.size() == g.levels.size() + 1);
  return out;
}

std::vector<std::string> all_measures() { return sfx::test::all_measures(); }

// p -> (a p.x, b p.y, c p.z)
TriangleMesh scaled_axes(TriangleMesh m, double a, double b, double c) {
  for (auto& p : m.vertices) p = Vec3{a * p.x, b * p.y, c * p.z};
  return m;
}

// The box [-h.x,h.x] x [-h.y,h.y] x [-h.z,h.z] with every face a grid (n.x x n.y x n.z cells along
// the axes), each grid square split into two triangles, oriented outward.
TriangleMesh grid_box(const Vec3& h, int nx, int ny, int nz) {
  TriangleMesh m;
  std::map<std::array<int, 3>, VertexId> ids;
  const int n[3] = {nx, ny, nz};
  auto vid = [&](std::array<int, 3> k) {
    auto it = ids.find(k);
    if (it != ids.end()) return it->second;
    m.vertices.push_back({h.x * (2.0 * k[0] / nx - 1), h.y * (2.0 * k[1] / ny - 1), h.z * (2.0 * k[2] / nz - 1)});
    return ids[k] = VertexId(m.vertices.size() - 1);
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;  // (u, w, axis) is right-handed
    for (int side = 0; side <= 1; ++side)
      for (int i = 0; i < n[u]; ++i)
        for (int j = 0; j < n[w]; ++j) {
          auto corner = [&](int di, int dj) {
            std::array<int, 3> k{};
            k[axis] = side * n[axis];
            k[u] = i + di;
            k[w] = j + dj;
            return vid(k);
          };
          const VertexId a = corner(0, 0), b = corner(1, 0), c = corner(1, 1), d = corner(0, 1);
          if (side == 1) {  // normal +axis: u x w
            m.triangles.push_back({a, b, c});
            m.triangles.push_back({a, c, d});
          } else {
            m.triangles.push_back({a, c, b});
            m.triangles.push_back({a, d, c});
          }
        }
  }
  m.source = "grid_box";
  return m;
}

}  // namespace

TEST_CASE("unit sphere sliced by height: zone areas, contour lengths, flat cones, radii", "[measuring][analytic]") {
  // Archimedes: the zone a < z < b of the unit sphere has area 2 pi (b - a), its centroid at
  // z = (a + b) / 2, and the mean of z over it is (a + b) / 2. The contour z = l is a circle of
  // radius sqrt(1 - l^2); with the apex at its centre the pseudo-cone is flat: area pi (1 - l^2).
  // A point of the sphere at height z lies at distance sqrt(1 + m^2 - 2 m z) from (0,0,m), so the
  // radii of a zone are attained on its boundary circles (or the pole of a cap).
  const auto mesh = sfx::testing::icosphere(5);
  const auto f = sfx::testing::height_field(mesh, {0, 0, 1});
  SkeletonSettings settings;
  settings.explicit_levels = {-0.6, -0.2, 0.3, 0.7};
  const auto g = build_skeletal_graph(mesh, f, settings);
  const auto node = node_by_interval(g);
  const std::vector<double> z = {-1, -0.6, -0.2, 0.3, 0.7, 1};  // zone i spans [z[i], z[i+1]]

  std::map<std::string, std::vector<double>> v;  // (the box of a sphere is arbitrary: no bbox-pair)
  for (const auto& name : sfx::test::graph_only_measures()) v[name] = measure(name, g, mesh, f);

  const double rel = 2e-3;  // polyhedral sphere (20480 faces) against the smooth one
  for (std::size_t i = 0; i + 1 < z.size(); ++i) {
    INFO("zone " << i << ": " << z[i] << " < z < " << z[i + 1]);
    const NodeId n = node.at(i);
    const double a = z[i], b = z[i + 1], m = (a + b) / 2;
    CHECK(v["area"][n] == Approx(2 * kPi * (b - a)).epsilon(rel));
    CHECK(v["mapping-value"][n] == Approx(m).margin(1e-3));
    CHECK(g.nodes[n].barycenter.z == Approx(m).margin(1e-3));
    auto dist = [m](double zz) { return std::sqrt(1 + m * m - 2 * m * zz); };
    CHECK(v["radius-min"][n] == Approx(std::min(dist(a), dist(b))).margin(2e-3));
    CHECK(v["radius-max"][n] == Approx(std::max(dist(a), dist(b))).margin(2e-3));
    CHECK(v["radius-min"][n] < v["radius-avg"][n]);
    CHECK(v["radius-avg"][n] < v["radius-max"][n]);

    const bool bottom = i == 0, top = i + 2 == z.size();
    const double up_len = 2 * kPi * std::sqrt(1 - b * b), down_len = 2 * kPi * std::sqrt(1 - a * a);
    const double up_cone = kPi * (1 - b * b), down_cone = kPi * (1 - a * a);
    // The caps are the minimum and the maximum: both sides count as zero there.
    CHECK(v["boundary-up-length"][n] == Approx(bottom || top ? 0 : up_len).epsilon(rel));
    CHECK(v["boundary-down-length"][n] == Approx(bottom || top ? 0 : down_len).epsilon(rel));
    CHECK(v["cone-up-area"][n] == Approx(bottom || top ? 0 : up_cone).epsilon(rel));
    CHECK(v["cone-down-area"][n] == Approx(bottom || top ? 0 : down_cone).epsilon(rel));
  }
}

TEST_CASE("capsule body bands: exact prism values", "[measuring][analytic]") {
  // Radius 1/2, body length 1 along z (z in [-1/2, 1/2]), 32 slices, body rings every 1/16.
  // Between rings the body is a prism over the regular 32-gon of circumradius r, so a level z = l
  // in the body cuts it in exactly that 32-gon (64 contour points: one per vertical edge at radius
  // r, one per quad diagonal on a chord): perimeter P = 64 r sin(pi/32), enclosed area
  // A = 16 r^2 sin(pi/16); a band of height h has area P h, centroid and mean of z at mid-height.
  const double r = 0.5;
  const int slices = 32, body_stacks = 16;
  const auto mesh = sfx::testing::capsule(r, 1.0, slices, 8, body_stacks);
  const auto f = sfx::testing::height_field(mesh, {0, 0, 1});
  SkeletonSettings settings;
  settings.explicit_levels = {-0.3, 0.05, 0.35};
  const auto g = build_skeletal_graph(mesh, f, settings);
  const auto node = node_by_interval(g);

  const double P = 64 * r * std::sin(kPi / 32), A = 16 * r * r * std::sin(kPi / 16);
  const double theta = 2 * kPi / slices;
  // Radius of the contour point on a diagonal from ring height z0 to z0 + 1/16 at height l.
  auto chord_radius = [&](double l) {
    const double z0 = std::floor((l + 0.5) * body_stacks) / body_stacks - 0.5;
    const double t = (l - z0) * body_stacks;
    return r * std::sqrt((1 - t) * (1 - t) + t * t + 2 * t * (1 - t) * std::cos(theta));
  };
  for (int band = 1; band <= 2; ++band) {
    const double a = settings.explicit_levels[band - 1], b = settings.explicit_levels[band];
    const double h = b - a, m = (a + b) / 2;
    INFO("band " << a << " < z < " << b);
    const NodeId n = node.at(band);
    CHECK(measure("area", g)[n] == Approx(P * h).epsilon(1e-9));
    CHECK(measure("boundary-up-length", g)[n] == Approx(P).epsilon(1e-9));
    CHECK(measure("boundary-down-length", g)[n] == Approx(P).epsilon(1e-9));
    CHECK(measure("cone-up-area", g)[n] == Approx(A).epsilon(1e-9));
    CHECK(measure("cone-down-area", g)[n] == Approx(A).epsilon(1e-9));
    CHECK(measure("mapping-value", g)[n] == Approx(m).epsilon(1e-9));

    // Vertices: the 32 ring vertices of each ring inside the band, and on each boundary
    // contour 32 points at radius r and 32 on the diagonals.
    std::vector<double> d;
    for (int k = 0; k <= body_stacks; ++k) {
      const double zk = -0.5 + double(k) / body_stacks;
      if (zk > a && zk < b)
        for (int s = 0; s < slices; ++s) d.push_back(std::hypot(r, zk - m));
    }
    for (double l : {a, b})
      for (int s = 0; s < slices; ++s) {
        d.push_back(std::hypot(r, l - m));
        d.push_back(std::hypot(chord_radius(l), l - m));
      }
    double sum = 0;
    for (double x : d) sum += x;
    CHECK(g.nodes[n].vertices.size() == d.size());
    CHECK(measure("radius-min", g)[n] == Approx(*std::min_element(d.begin(), d.end())).epsilon(1e-9));
    CHECK(measure("radius-max", g)[n] == Approx(std::hypot(r, h / 2)).epsilon(1e-9));
    CHECK(measure("radius-avg", g)[n] == Approx(sum / double(d.size())).epsilon(1e-9));
  }
  // The hemispherical ends are the minimum and the maximum.
  for (std::size_t i : {std::size_t(0), std::size_t(3)}) {
    for (const char* name : {"boundary-up-length", "boundary-down-length", "cone-up-area", "cone-down-area"})
      CHECK(measure(name, g)[node.at(i)] == 0);
  }
}

TEST_CASE("region areas add up to the surface area", "[measuring][analytic]") {
  for (const auto& mesh : {sfx::testing::torus(0.7, 0.3), sfx::testing::star(5, 0.06)}) {
    INFO(mesh.source);
    const auto f = sfx::testing::distance_field(mesh, {0.2, 0.1, 0.05});
    const auto g = build_skeletal_graph(mesh, f);
    double sum = 0;
    for (double a : measure("area", g)) sum += a;
    CHECK(sum == Approx(sfx::testing::mesh_area(mesh)).epsilon(1e-9));
  }
}

TEST_CASE("box sliced along its long axis: exact slice values and bounding-box pairs", "[measuring][analytic][bbox]") {
  // The box [-1,1] x [-B,B] x [-C,C], each face a grid of squares of side 0.2 / 0.2 / 0.1.
  // The minimal oriented box of a box is the box: faces normal to x are the smallest (4BC), then
  // y (4C), then z (4B), so P1,2 = (+-1,0,0), P3,4 = (0,+-B,0), P5,6 = (0,0,+-C).
  // With f = x, a slice a < x < b away from the ends has area 4(B+C)(b-a), barycenter
  // ((a+b)/2, 0, 0), and its contours are rectangles of perimeter 4(B+C) enclosing 4BC (flat
  // cones, apex at the centre); its farthest vertices are the contour corners.
  const double B = 0.6, C = 0.3;
  const auto mesh = grid_box({1, B, C}, 10, 6, 6);
  REQUIRE(sfx::testing::manifold_problem(mesh).empty());
  REQUIRE(sfx::testing::signed_volume(mesh) == Approx(8 * B * C));
  const auto f = sfx::testing::height_field(mesh, {1, 0, 0});
  SkeletonSettings settings;
  settings.explicit_levels = {-0.55, -0.1, 0.35, 0.75};
  const auto g = build_skeletal_graph(mesh, f, settings);
  const auto node = node_by_interval(g);
  std::map<std::string, std::vector<double>> v;
  for (const auto& name : all_measures()) v[name] = measure(name, g, mesh, f);

  const std::vector<double> x = {-1, -0.55, -0.1, 0.35, 0.75, 1};
  for (std::size_t i = 0; i < node.size(); ++i) {
    const double a = x[i], b = x[i + 1], h = b - a;
    INFO("slice " << a << " < x < " << b);
    const NodeId n = node.at(i);
    const bool first = i == 0, last = i + 1 == node.size();
    // The end slices also carry an end face (area 4BC at x = +-1).
    const double lateral = 4 * (B + C) * h, end_face = first || last ? 4 * B * C : 0;
    const double xr = ((a + b) / 2 * lateral + (first ? -1 : last ? 1 : 0) * end_face) / (lateral + end_face);
    CHECK(v["area"][n] == Approx(lateral + end_face).epsilon(1e-9));
    const Vec3 c = g.nodes[n].barycenter;
    CHECK(c.x == Approx(xr).margin(1e-9));
    CHECK(std::hypot(c.y, c.z) < 1e-9);
    CHECK(v["bbox-pair-1"][n] == Approx(1 - std::abs(xr)).margin(1e-6));
    CHECK(v["bbox-pair-2"][n] == Approx(std::hypot(xr, B)).margin(1e-6));
    CHECK(v["bbox-pair-3"][n] == Approx(std::hypot(xr, C)).margin(1e-6));
    if (first || last) {
      for (const char* name : {"boundary-up-length", "boundary-down-length", "cone-up-area", "cone-down-area"})
        CHECK(v[name][n] == 0);
      continue;
    }
    CHECK(v["mapping-value"][n] == Approx((a + b) / 2).margin(1e-9));
    CHECK(v["boundary-up-length"][n] == Approx(4 * (B + C)).epsilon(1e-9));
    CHECK(v["boundary-down-length"][n] == Approx(4 * (B + C)).epsilon(1e-9));
    CHECK(v["cone-up-area"][n] == Approx(4 * B * C).epsilon(1e-9));
    CHECK(v["cone-down-area"][n] == Approx(4 * B * C).epsilon(1e-9));
    CHECK(v["radius-max"][n] == Approx(std::sqrt(B * B + C * C + h * h / 4)).epsilon(1e-9));
  }
}

namespace {

// Shapes for the checks below: a torus, a five-armed star, a genus-2 surface (marching tetrahedra).
std::vector<TriangleMesh> various_shapes() {
  return {sfx::testing::torus(0.7, 0.3), sfx::testing::star(5, 0.06), sfx::testing::genus_surface(2, 0.1)};
}

void check_finite_per_node(const std::vector<std::string>& names) {
  for (const auto& raw : various_shapes()) {
    auto mesh = raw;
    normalize(mesh);
    const auto f = sfx::testing::distance_field(mesh, sfx::testing::area_barycenter(mesh));
    const auto g = build_skeletal_graph(mesh, f);
    for (const auto& name : names) {
      INFO(mesh.source << ", " << name);
      const auto values = measure(name, g, mesh, f);
      REQUIRE(values.size() == g.node_count());
      for (double x : values) CHECK(std::isfinite(x));
    }
  }
}

}  // namespace

TEST_CASE("graph measures return one finite value per node on various shapes", "[measuring][analytic]") {
  check_finite_per_node(sfx::test::graph_only_measures());
}

TEST_CASE("bbox-pair measures return one finite value per node on various shapes", "[measuring][analytic][bbox]") {
  check_finite_per_node({"bbox-pair-1", "bbox-pair-2", "bbox-pair-3"});
}

namespace {

// Values of the measures `names` on `mesh` after the pipeline's normalization (minimal enclosing
// sphere -> unit sphere), with f the distance from the surface barycenter (itself invariant).
// The graph changes where a level meets a critical value of f (the symmetric shapes below have
// saddles at simple fractions of the range, e.g. 0.7 on the ellipsoid, exactly a uniform level),
// so the levels sit at generic fractions of the range instead.
std::map<std::string, std::vector<double>> normalized_values(TriangleMesh mesh, const std::vector<std::string>& names) {
  normalize(mesh);
  const auto f = sfx::testing::distance_field(mesh, sfx::testing::area_barycenter(mesh));
  const auto [lo, hi] = std::minmax_element(f.values.begin(), f.values.end());
  SkeletonSettings settings;
  for (int i = 0; i < 15; ++i) settings.explicit_levels.push_back(*lo + (*hi - *lo) * (i + 0.6180339887) / 15.5);
  const auto g = build_skeletal_graph(mesh, f, settings);
  std::map<std::string, std::vector<double>> out;
  for (const auto& name : names) out[name] = measure(name, g, mesh, f);
  return out;
}

void check_similarity_invariance(const std::vector<std::string>& names) {
  // Shapes without rotational symmetry, so that the minimal oriented box is unique.
  // Coarse (642 and 602 vertices): the oriented box dominates the cost.
  const std::vector<TriangleMesh> shapes = {scaled_axes(sfx::testing::icosphere(3), 1, 0.7, 0.4),
                                            scaled_axes(sfx::testing::capsule(0.4, 1.2, 24, 6, 14), 1, 0.8, 1)};
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const auto reference = normalized_values(shapes[s], names);
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const auto moved =
          normalized_values(sfx::testing::transformed(shapes[s], sfx::testing::random_similarity(seed)), names);
      for (const auto& [name, want] : reference) {
        INFO("shape " << s << ", seed " << seed << ", " << name);
        const auto& got = moved.at(name);
        REQUIRE(got.size() == want.size());
        for (std::size_t i = 0; i < got.size(); ++i) CHECK(got[i] == Approx(want[i]).margin(1e-6));
      }
    }
  }
}

}  // namespace

TEST_CASE("graph measures are invariant under similarity transforms (renormalized)",
          "[measuring][analytic][invariance]") {
  check_similarity_invariance(sfx::test::graph_only_measures());
}

TEST_CASE("bbox-pair measures are invariant under similarity transforms (renormalized)",
          "[measuring][analytic][invariance][bbox]") {
  check_similarity_invariance({"bbox-pair-1", "bbox-pair-2", "bbox-pair-3"});
}
