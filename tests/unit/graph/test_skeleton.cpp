// G^f on analytic shapes with known answers (paper §4.1): path graphs of capsules, one cycle per
// handle, stars, exact level hits, analytic zone areas and contour lengths, invariance.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include <sfx/error.hpp>
#include <sfx/graph/skeleton.hpp>

#include "graph_checks.hpp"
#include "support/shapes.hpp"

using namespace sfx;
using namespace sfx::testing;

namespace {
constexpr double kPi = 3.14159265358979323846;

double integral_of_f(const TriangleMesh& mesh, const ScalarField& f) {
  double s = 0;
  for (const auto& t : mesh.triangles)
    s += triangle_area(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]) * (f[t[0]] + f[t[1]] + f[t[2]]) /
         3.0;
  return s;
}

// Facts every G^f must satisfy, whatever the shape.
void check_invariants(const TriangleMesh& mesh, const ScalarField& f, const SkeletalGraph& g) {
  const double area = mesh_area(mesh);
  CHECK(std::abs(total_area(g) - area) <= 1e-9 * area);
  double weighted = 0;
  int chi = 0;
  std::size_t vertices = 0;
  for (std::size_t n = 0; n < g.node_count(); ++n) {
    const auto& r = g.nodes[n];
    INFO("node " << n << " interval " << r.interval);
    weighted += r.area * r.f_mean;
    chi += r.euler_characteristic;
    vertices += r.mesh_vertices.size();
    CHECK(r.genus >= 0);
    CHECK((2 - r.euler_characteristic - int(r.boundary.size())) % 2 == 0);
    CHECK(r.f_min <= r.f_max);
    if (r.area > 0) {
      CHECK(r.f_mean >= r.f_min - 1e-12);
      CHECK(r.f_mean <= r.f_max + 1e-12);
    }
    const double below = r.interval == 0 ? g.f_min : g.levels[r.interval - 1];
    const double above = r.interval == g.levels.size() ? g.f_max : g.levels[r.interval];
    CHECK(r.f_min >= below);
    CHECK(r.f_max <= above);
    for (auto v : r.mesh_vertices) {
      CHECK(f[v] >= below);
      CHECK((f[v] < above || r.interval == g.levels.size()));
    }
    CHECK(r.vertices.size() >= r.mesh_vertices.size());
    for (auto a : r.boundary) CHECK((g.arcs[a].lower == n || g.arcs[a].upper == n));
  }
  // Contours have chi = 0, so the regions' Euler characteristics add up to the surface's.
  CHECK(chi == euler_characteristic(mesh));
  CHECK(vertices == mesh.vertex_count());
  CHECK(std::abs(weighted - integral_of_f(mesh, f)) <= 1e-9 * std::max(1.0, std::abs(integral_of_f(mesh, f))));
  for (std::size_t a = 0; a < g.arc_count(); ++a) {
    const auto& arc = g.arcs[a];
    INFO("arc " << a << " level " << arc.level);
    REQUIRE(arc.level < g.levels.size());
    CHECK(g.nodes[arc.lower].interval == arc.level);
    CHECK(g.nodes[arc.upper].interval == arc.level + 1);
    REQUIRE(!arc.polyline.empty());
    double length = 0;
    for (std::size_t i = 0; i < arc.polyline.size(); ++i) {
      const double seg = distance(arc.polyline[i], arc.polyline[(i + 1) % arc.polyline.size()]);
      if (arc.polyline.size() > 1) CHECK(seg > 0);  // no zero-length segments, closing one included
      length += seg;
    }
    CHECK(arc.length == Approx(length).margin(1e-12));
  }
  for (std::size_t k = 1; k < g.levels.size(); ++k) CHECK(g.levels[k] > g.levels[k - 1]);
  if (!g.levels.empty()) {
    CHECK(g.levels.front() > g.f_min);
    CHECK(g.levels.back() < g.f_max);
  }
}

SkeletonSettings with_levels(int n) {
  SkeletonSettings s;
  s.levels = n;
  return s;
}
}  // namespace

TEST_CASE("capsule along z under height is a path of N+1 nodes", "[skeleton]") {
  const auto mesh = capsule(0.3, 1.2, 48, 12, 24);
  const auto f = height_field(mesh, {0, 0, 1});
  for (int n : {1, 5, 15, 40}) {
    INFO("levels " << n);
    const auto g = build_skeletal_graph(mesh, f, with_levels(n));
    check_invariants(mesh, f, g);
    CHECK(g.node_count() == std::size_t(n) + 1);
    CHECK(is_interval_path(g));
    CHECK(independent_cycles(g) == 0);
    CHECK(g.refinement_rounds == 0);
    CHECK(g.warnings.empty());
    CHECK(g.f_min == Approx(-0.9));
    CHECK(g.f_max == Approx(0.9));
    for (std::size_t k = 0; k + 1 < g.node_count(); ++k) CHECK(g.nodes[k].barycenter.z < g.nodes[k + 1].barycenter.z);
    // Caps are disks (chi 1), the rest annuli (chi 0).
    CHECK(g.nodes.front().euler_characteristic == 1);
    CHECK(g.nodes.back().euler_characteristic == 1);
    for (std::size_t k = 1; k + 1 < g.node_count(); ++k) CHECK(g.nodes[k].euler_characteristic == 0);
    // Contours on the cylinder are circles of the capsule's radius.
    for (const auto& arc : g.arcs) {
      const double z = g.levels[arc.level];
      if (std::abs(z) < 0.6) CHECK(arc.length == Approx(2 * kPi * 0.3).epsilon(2e-3));
      CHECK(std::abs(arc.barycenter.z - z) < 1e-12);
      CHECK(std::hypot(arc.barycenter.x, arc.barycenter.y) < 1e-9);
    }
  }
}

TEST_CASE("torus has exactly one cycle under height along an in-plane or the normal axis", "[skeleton]") {
  const auto mesh = torus(1.0, 0.4, 96, 48);
  for (const Vec3 axis : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0.6, 0.8, 0}, Vec3{0, 0, 1}}) {
    INFO("axis " << axis.x << " " << axis.y << " " << axis.z);
    const auto f = height_field(mesh, axis);
    const auto g = build_skeletal_graph(mesh, f);
    check_invariants(mesh, f, g);
    CHECK(independent_cycles(g) == 1);
    CHECK(connected_components(g) == 1);
    CHECK(g.warnings.empty());
    for (const auto& r : g.nodes) CHECK(r.genus == 0);
  }
  // In-plane height: two branches around the hole, so two nodes in every interval between the saddles.
  const auto g = build_skeletal_graph(mesh, height_field(mesh, {1, 0, 0}));
  std::size_t doubled = 0;
  for (std::size_t k = 0; k <= g.levels.size(); ++k) {
    std::size_t count = 0;
    for (const auto& r : g.nodes) count += r.interval == k;
    CHECK(count >= 1);
    CHECK(count <= 2);
    const double lo = k == 0 ? -1.4 : g.levels[k - 1], hi = k == g.levels.size() ? 1.4 : g.levels[k];
    if (lo > -0.6 && hi < 0.6) CHECK(count == 2);
    doubled += count == 2;
  }
  CHECK(doubled >= 5);

  // One level through the hole: two U-shaped halves sharing two contours, hence two arcs.
  const auto halves = build_skeletal_graph(mesh, height_field(mesh, {1, 0, 0}), with_levels(1));
  REQUIRE(halves.node_count() == 2);
  REQUIRE(halves.arc_count() == 2);
  for (const auto& arc : halves.arcs) {
    CHECK(arc.lower == 0);
    CHECK(arc.upper == 1);
    CHECK(arc.length == Approx(2 * kPi * 0.4).epsilon(2e-3));
    CHECK(std::abs(std::abs(arc.barycenter.y) - 1.0) < 1e-3);  // one contour on each side of the hole
  }
  CHECK(halves.arcs[0].barycenter.y * halves.arcs[1].barycenter.y < 0);
  CHECK(independent_cycles(halves) == 1);
  CHECK(halves.refinement_rounds == 0);
}

TEST_CASE("genus-2 and genus-3 surfaces give two and three cycles", "[skeleton]") {
  for (int genus : {2, 3}) {
    const auto mesh = genus_surface(genus);
    REQUIRE(mesh_genus(mesh) == genus);
    const Vec3 center = area_barycenter(mesh);
    for (int which = 0; which < 3; ++which) {
      const auto f = which == 0   ? height_field(mesh, {1, 0, 0})
                     : which == 1 ? height_field(mesh, {0.3, 1, 0.2})
                                  : distance_field(mesh, center);
      INFO("genus " << genus << " field " << which);
      const auto g = build_skeletal_graph(mesh, f);
      check_invariants(mesh, f, g);
      CHECK(independent_cycles(g) == std::size_t(genus));
      CHECK(connected_components(g) == 1);
      CHECK(g.warnings.empty());
    }
  }
}

TEST_CASE("refinement inserts levels until no region has a handle", "[skeleton]") {
  for (int genus : {1, 2, 3}) {
    const auto mesh = genus_surface(genus);
    const auto f = height_field(mesh, {1, 0, 0});
    INFO("genus " << genus);
    // One level (or none) cannot separate the saddles of the handles.
    for (int n : {0, 1}) {
      if (genus == 1 && n == 1) continue;  // a level through the middle already cuts the one handle
      auto s = with_levels(n);
      s.refine = false;
      const auto coarse = build_skeletal_graph(mesh, f, s);
      check_invariants(mesh, f, coarse);
      int handles = 0;
      for (const auto& r : coarse.nodes) handles += r.genus;
      CHECK(handles > 0);
      CHECK(int(independent_cycles(coarse)) + handles == genus);
      REQUIRE(coarse.warnings.size() == 1);
      CHECK(coarse.warnings[0].find("genus") != std::string::npos);
      CHECK(coarse.refinement_rounds == 0);

      s.refine = true;
      const auto refined = build_skeletal_graph(mesh, f, s);
      check_invariants(mesh, f, refined);
      CHECK(refined.refinement_rounds >= 1);
      CHECK(refined.refinement_rounds <= s.max_refinement_rounds);
      CHECK(refined.levels.size() > coarse.levels.size());
      CHECK(independent_cycles(refined) == std::size_t(genus));
      CHECK(refined.warnings.empty());
      // The requested levels are kept; refinement only adds.
      for (double level : coarse.levels)
        CHECK(std::find(refined.levels.begin(), refined.levels.end(), level) != refined.levels.end());
    }
  }
  // Hitting the bound keeps the graph and says which interval still has a handle.
  const auto mesh = genus_surface(2);
  const auto f = height_field(mesh, {1, 0, 0});
  auto s = with_levels(0);
  s.max_refinement_rounds = 0;
  const auto g = build_skeletal_graph(mesh, f, s);
  CHECK(g.node_count() == 1);
  CHECK(g.nodes[0].genus == 2);
  REQUIRE(g.warnings.size() == 1);
  CHECK(g.warnings[0].find("interval 0") != std::string::npos);
  CHECK(g.warnings[0].find("max_refinement_rounds") != std::string::npos);
}

TEST_CASE("constant and centre-distance fields on a sphere give one node and a warning", "[skeleton]") {
  const auto sphere = icosphere(4, 1.0);
  const auto f = distance_field(sphere, area_barycenter(sphere));  // constant up to rounding
  const auto g = build_skeletal_graph(sphere, f);
  check_invariants(sphere, f, g);
  CHECK(g.node_count() == 1);
  CHECK(g.arc_count() == 0);
  CHECK(g.levels.empty());
  REQUIRE(g.warnings.size() == 1);
  CHECK(g.warnings[0].find("constant") != std::string::npos);
  CHECK(g.nodes[0].area == Approx(mesh_area(sphere)).epsilon(1e-12));
  CHECK(g.nodes[0].euler_characteristic == 2);

  const auto t = torus(1.0, 0.4, 32, 16);
  ScalarField constant{std::vector<double>(t.vertex_count(), 3.0)};
  const auto gt = build_skeletal_graph(t, constant);
  CHECK(gt.node_count() == 1);
  CHECK(gt.arc_count() == 0);
  CHECK(gt.nodes[0].genus == 1);  // nothing to refine
  CHECK(gt.nodes[0].f_mean == Approx(3.0));
  CHECK(gt.nodes[0].mesh_vertices.size() == t.vertex_count());
  CHECK(gt.warnings.size() == 1);
}

TEST_CASE("star with k arms under distance from the centre has one node of degree k", "[skeleton]") {
  for (int k = 3; k <= 5; ++k) {
    INFO(k << " arms");
    const auto mesh = star(k);
    const auto f = distance_field(mesh, {0, 0, 0});
    const auto g = build_skeletal_graph(mesh, f);
    check_invariants(mesh, f, g);
    CHECK(independent_cycles(g) == 0);
    CHECK(connected_components(g) == 1);
    const auto d = degrees(g);
    std::size_t hubs = 0, leaves = 0;
    for (std::size_t n = 0; n < d.size(); ++n) {
      if (d[n] == std::size_t(k)) {
        ++hubs;
        CHECK(g.nodes[n].interval == 0);
        CHECK(norm(g.nodes[n].barycenter) < 0.05);  // the ball, by symmetry
      } else {
        CHECK(d[n] <= 2);
      }
      leaves += d[n] == 1;
    }
    CHECK(hubs == 1);
    CHECK(leaves == std::size_t(k));
  }
}

TEST_CASE("levels through mesh vertices: exact topology, no zero-length segments", "[skeleton]") {
  // f = ring index on a uv sphere, levels at every integer: each level passes through a ring.
  const int slices = 24, stacks = 12;
  const auto mesh = uv_sphere(slices, stacks, 1.0);
  ScalarField f;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    if (v == 0)
      f.values.push_back(0);
    else if (v + 1 == mesh.vertex_count())
      f.values.push_back(stacks);
    else
      f.values.push_back(double(1 + (v - 1) / slices));
  }
  SkeletonSettings s;
  for (int i = 1; i < stacks; ++i) s.explicit_levels.push_back(i);
  const auto g = build_skeletal_graph(mesh, f, s);
  check_invariants(mesh, f, g);
  CHECK(g.node_count() == std::size_t(stacks));
  CHECK(is_interval_path(g));
  CHECK(g.warnings.empty());
  for (const auto& arc : g.arcs) {
    const int ring = int(arc.level) + 1;  // level value
    const double rho = std::sin(kPi * ring / stacks);
    CHECK(arc.polyline.size() == std::size_t(slices));
    CHECK(arc.length == Approx(slices * 2 * rho * std::sin(kPi / slices)).epsilon(1e-12));
    for (const auto& p : arc.polyline) CHECK(p.z == Approx(-std::cos(kPi * ring / stacks)).margin(1e-12));
  }
  // A vertex on a level belongs to the region above; contour points there are not duplicated.
  for (std::size_t k = 0; k < g.node_count(); ++k) {
    const auto& r = g.nodes[k];
    CHECK(r.mesh_vertices.size() == (k == 0 ? 1u : (k + 1 == g.node_count() ? slices + 1u : std::size_t(slices))));
    std::set<std::tuple<double, double, double>> unique;
    for (const auto& p : r.vertices) unique.insert({p.x, p.y, p.z});
    CHECK(unique.size() == r.vertices.size());
  }
  // The south fan lies entirely below level 1: the bottom region is exactly its area.
  double fan = 0;
  for (int i = 0; i < slices; ++i) {
    const auto& t = mesh.triangles[i];
    fan += triangle_area(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
  }
  CHECK(g.nodes[0].area == Approx(fan).epsilon(1e-12));

  // Integer-valued, non-monotone field on a torus with integer levels.
  const auto t = torus(1.0, 0.4, 64, 32);
  ScalarField rounded;
  for (const auto& p : t.vertices) rounded.values.push_back(std::round(4 * p.x));
  SkeletonSettings si;  // f takes the values -6 .. 6
  for (int i = -5; i <= 5; ++i) si.explicit_levels.push_back(i);
  const auto gt = build_skeletal_graph(t, rounded, si);
  check_invariants(t, rounded, gt);
  CHECK(independent_cycles(gt) == 1);
  CHECK(gt.warnings.empty());
}

TEST_CASE("sphere sliced by height: zone areas 2 pi R h, contour lengths 2 pi r", "[skeleton]") {
  const double R = 1.5;
  const auto mesh = icosphere(5, R);
  const auto f = height_field(mesh, {0, 0, 1});
  const auto g = build_skeletal_graph(mesh, f, with_levels(7));
  check_invariants(mesh, f, g);
  REQUIRE(g.node_count() == 8);
  REQUIRE(is_interval_path(g));
  for (std::size_t k = 0; k < g.node_count(); ++k) {
    const auto& r = g.nodes[k];
    const double z0 = k == 0 ? -R : g.levels[k - 1], z1 = k == 7 ? R : g.levels[k];
    INFO("zone " << k << " z in [" << z0 << ", " << z1 << "]");
    CHECK(r.area == Approx(2 * kPi * R * (z1 - z0)).epsilon(5e-3));
    CHECK(r.barycenter.z == Approx((z0 + z1) / 2).margin(5e-3));  // Archimedes: uniform in z
    CHECK(std::hypot(r.barycenter.x, r.barycenter.y) < 5e-3);
    CHECK(r.f_mean == Approx((z0 + z1) / 2).margin(5e-3));
    CHECK(r.f_min == Approx(z0).margin(1e-9));
    CHECK(r.f_max == Approx(z1).margin(1e-9));
    CHECK(r.genus == 0);
    CHECK(r.euler_characteristic == ((k == 0 || k == 7) ? 1 : 0));
  }
  for (const auto& arc : g.arcs) {
    const double z = g.levels[arc.level];
    CHECK(arc.length == Approx(2 * kPi * std::sqrt(R * R - z * z)).epsilon(2e-3));
    CHECK(arc.barycenter.z == Approx(z).margin(1e-12));
    CHECK(std::hypot(arc.barycenter.x, arc.barycenter.y) < 1e-3);
    for (const auto& p : arc.polyline) CHECK(p.z == Approx(z).margin(1e-12));
    // Seen from outside the upper region is on the left: counter-clockwise seen from +z.
    double twice_area = 0;
    for (std::size_t i = 0; i < arc.polyline.size(); ++i) {
      const auto& p = arc.polyline[i];
      const auto& q = arc.polyline[(i + 1) % arc.polyline.size()];
      twice_area += p.x * q.y - q.x * p.y;
    }
    CHECK(twice_area / 2 == Approx(kPi * (R * R - z * z)).epsilon(3e-3));
  }
}

TEST_CASE("explicit levels are used as given and checked", "[skeleton]") {
  const auto mesh = capsule(0.3, 1.2, 32, 8, 12);
  const auto f = height_field(mesh, {0, 0, 1});
  SkeletonSettings s;
  s.explicit_levels = {-0.5, 0.01, 0.25};
  const auto g = build_skeletal_graph(mesh, f, s);
  check_invariants(mesh, f, g);
  CHECK(g.levels == s.explicit_levels);
  CHECK(g.node_count() == 4);
  CHECK(is_interval_path(g));
  for (const auto& arc : g.arcs) CHECK(arc.barycenter.z == Approx(s.explicit_levels[arc.level]).margin(1e-12));
  CHECK(g.nodes[1].area == Approx(2 * kPi * 0.3 * 0.51).epsilon(3e-3));

  auto bad = s;
  bad.explicit_levels = {0.2, 0.1};
  CHECK_THROWS_AS(build_skeletal_graph(mesh, f, bad), ConfigError);
  CHECK_THROWS_WITH(build_skeletal_graph(mesh, f, bad), Catch::Contains("strictly increasing"));
  bad.explicit_levels = {-0.5, 0.9};  // f_max itself is not inside the open range
  CHECK_THROWS_WITH(build_skeletal_graph(mesh, f, bad), Catch::Contains("explicit level 1"));
  bad.explicit_levels = {std::nan("")};
  CHECK_THROWS_AS(build_skeletal_graph(mesh, f, bad), ConfigError);
  CHECK_THROWS_AS(build_skeletal_graph(mesh, f, with_levels(-1)), ConfigError);
}

TEST_CASE("bad fields and meshes are refused with the element named", "[skeleton]") {
  auto mesh = icosphere(2);
  mesh.source = "ball.off";
  auto f = height_field(mesh, {0, 0, 1});
  ScalarField short_f{std::vector<double>(f.values.begin(), f.values.end() - 1)};
  CHECK_THROWS_AS(build_skeletal_graph(mesh, short_f), Error);
  CHECK_THROWS_WITH(build_skeletal_graph(mesh, short_f),
                    Catch::Contains("161 values") && Catch::Contains("162 vertices"));
  auto nan_f = f;
  nan_f.values[5] = std::nan("");
  CHECK_THROWS_WITH(build_skeletal_graph(mesh, nan_f), Catch::Contains("vertex 5") && Catch::Contains("finite"));
  nan_f.values[5] = INFINITY;
  CHECK_THROWS_AS(build_skeletal_graph(mesh, nan_f), Error);

  auto open = mesh;
  open.triangles.pop_back();
  CHECK_THROWS_AS(build_skeletal_graph(open, f), MeshError);
  CHECK_THROWS_WITH(build_skeletal_graph(open, f), Catch::Contains("ball.off") && Catch::Contains("1 face(s)"));
  auto flipped = mesh;
  std::swap(flipped.triangles[7][1], flipped.triangles[7][2]);
  CHECK_THROWS_WITH(build_skeletal_graph(flipped, f), Catch::Contains("inconsistently oriented"));
  auto out_of_range = mesh;
  out_of_range.triangles[3][0] = 1000;
  CHECK_THROWS_WITH(build_skeletal_graph(out_of_range, f), Catch::Contains("face 3"));
  TriangleMesh empty;
  CHECK_THROWS_AS(build_skeletal_graph(empty, ScalarField{}), MeshError);
}

TEST_CASE("multiresolution graphs nest: N, 2N+1, 4N+3 levels", "[skeleton]") {
  const auto sphere = icosphere(4);
  const auto f = height_field(sphere, {0.2, 0.1, 1});
  const auto graphs = build_multiresolution(sphere, f, 3, 4);
  REQUIRE(graphs.size() == 4);
  std::size_t expected = 3;
  for (std::size_t r = 0; r < graphs.size(); ++r) {
    check_invariants(sphere, f, graphs[r]);
    CHECK(graphs[r].levels.size() == expected);
    CHECK(graphs[r].node_count() == expected + 1);
    CHECK(is_interval_path(graphs[r]));
    if (r > 0) {
      const auto& coarse = graphs[r - 1].levels;
      const auto& fine = graphs[r].levels;
      CHECK(std::includes(fine.begin(), fine.end(), coarse.begin(), coarse.end()));
    }
    expected = 2 * expected + 1;
  }
  // The uniform levels of a coarse resolution are exactly every other fine one.
  CHECK(graphs[0].levels == uniform_levels(graphs[0].f_min, graphs[0].f_max, 3));

  // Refinement levels of a coarse graph are carried to the finer ones.
  const auto mesh = genus_surface(2);
  const auto h = height_field(mesh, {1, 0, 0});
  const auto chain = build_multiresolution(mesh, h, 0, 3);
  REQUIRE(chain.size() == 3);
  for (std::size_t r = 0; r < chain.size(); ++r) {
    CHECK(independent_cycles(chain[r]) == 2);
    if (r > 0)
      CHECK(std::includes(chain[r].levels.begin(), chain[r].levels.end(), chain[r - 1].levels.begin(),
                          chain[r - 1].levels.end()));
  }
  CHECK(chain[0].refinement_rounds >= 1);
  CHECK_THROWS_AS(build_multiresolution(mesh, h, 3, 0), ConfigError);
}

TEST_CASE("similarity transforms of the mesh give an isomorphic, similar graph", "[skeleton]") {
  for (int shape = 0; shape < 2; ++shape) {
    const auto mesh = shape == 0 ? star(4) : genus_surface(2);
    const auto f = distance_field(mesh, area_barycenter(mesh) + Vec3{0.05, 0.02, 0.01});
    const auto g = build_skeletal_graph(mesh, f);
    for (std::uint64_t seed : {11u, 12u, 13u}) {
      INFO("shape " << shape << " seed " << seed);
      const auto sim = random_similarity(seed);
      const auto moved = transformed(mesh, sim);
      const auto h = build_skeletal_graph(moved, f);  // same f values
      check_invariants(moved, f, h);
      REQUIRE(h.node_count() == g.node_count());
      REQUIRE(h.arc_count() == g.arc_count());
      CHECK(h.levels == g.levels);
      CHECK(degrees(h) == degrees(g));
      const double s2 = sim.scale * sim.scale;
      std::vector<double> ga, ha;
      for (std::size_t n = 0; n < g.node_count(); ++n) {
        ga.push_back(g.nodes[n].area * s2);
        ha.push_back(h.nodes[n].area);
        CHECK(h.nodes[n].interval == g.nodes[n].interval);
        CHECK(h.nodes[n].f_mean == Approx(g.nodes[n].f_mean).epsilon(1e-9));
        CHECK(distance(h.nodes[n].barycenter, sim.apply(g.nodes[n].barycenter)) < 1e-9 * sim.scale + 1e-9);
      }
      std::sort(ga.begin(), ga.end());
      std::sort(ha.begin(), ha.end());
      for (std::size_t n = 0; n < ga.size(); ++n) CHECK(ha[n] == Approx(ga[n]).epsilon(1e-9));
      for (std::size_t a = 0; a < g.arc_count(); ++a)
        CHECK(h.arcs[a].length == Approx(g.arcs[a].length * sim.scale).epsilon(1e-9));
    }
  }
}
