// MeshGeodesicSolver, farthest-point sampling and the integral geodesic distance on analytic shapes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include <sfx/error.hpp>
#include <sfx/geodesic/geodesic.hpp>
#include <sfx/geometry/mesh_geometry.hpp>

#include "mapping_support.hpp"
#include "support/shapes.hpp"

using namespace sfx;
using sfx::testing::great_circle;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct ErrorStats {
  double max_relative = 0, mean_relative = 0;
};

// Relative error of d against the great-circle distance from `source`, over the vertices at
// least `min_distance` away (relative errors near the source say nothing about the method).
ErrorStats sphere_error(const TriangleMesh& mesh, VertexId source, const std::vector<double>& d,
                        double min_distance = 0.2) {
  ErrorStats s;
  std::size_t count = 0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const double truth = great_circle(mesh.vertices[source], mesh.vertices[v]);
    if (truth < min_distance) continue;
    const double rel = std::abs(d[v] - truth) / truth;
    s.max_relative = std::max(s.max_relative, rel);
    s.mean_relative += rel;
    ++count;
  }
  s.mean_relative /= static_cast<double>(count);
  return s;
}

VertexId farthest_from_barycenter(const TriangleMesh& mesh) {
  const Vec3 c = surface_barycenter(mesh);
  VertexId best = 0;
  for (std::size_t v = 1; v < mesh.vertex_count(); ++v)
    if (distance(mesh.vertices[v], c) > distance(mesh.vertices[best], c)) best = static_cast<VertexId>(v);
  return best;
}

}  // namespace

TEST_CASE("geodesic method names parse and print", "[geodesic]") {
  for (auto m : {GeodesicMethod::heat, GeodesicMethod::exact, GeodesicMethod::dijkstra})
    CHECK(parse_geodesic_method(to_string(m)) == m);
  CHECK(geodesic_method_names() == std::vector<std::string>{"heat", "exact", "dijkstra"});
  try {
    parse_geodesic_method("heta");
    FAIL("no exception");
  } catch (const ConfigError& e) {
    CHECK_THAT(e.what(), Catch::Contains("'heta'") && Catch::Contains("heat, exact or dijkstra"));
  }
}

TEST_CASE("exact geodesics on a fine icosphere match great circles within 1e-3", "[geodesic]") {
  const TriangleMesh sphere = sfx::testing::icosphere(4);  // 2562 vertices
  const MeshGeodesicSolver solver(sphere, GeodesicMethod::exact);
  const std::vector<double> d = solver.distances_from(VertexId{0});
  const ErrorStats e = sphere_error(sphere, 0, d);
  INFO("max relative error " << e.max_relative << ", mean " << e.mean_relative);
  CHECK(d[0] == 0.0);
  CHECK(e.max_relative < 1e-3);
  // Vertex 3 is the antipode of vertex 0 (icosahedron vertices (-1, t, 0) and (1, -t, 0)).
  CHECK(d[3] == Approx(kPi).epsilon(1e-3));
}

TEST_CASE("heat geodesics on an icosphere are within a few percent of great circles", "[geodesic]") {
  const TriangleMesh sphere = sfx::testing::icosphere(4);  // edge length ~0.07
  const MeshGeodesicSolver solver(sphere, GeodesicMethod::heat);
  for (VertexId source : {VertexId{0}, VertexId{1000}, VertexId{2561}}) {
    const std::vector<double> d = solver.distances_from(source);
    const ErrorStats e = sphere_error(sphere, source, d);
    // The heat method smooths over a few edge lengths around the source (time step = h^2): its
    // absolute error is roughly constant, so relative errors are judged from 0.5 on.
    const ErrorStats far = sphere_error(sphere, source, d, 0.5);
    double worst_abs = 0;
    for (std::size_t v = 0; v < d.size(); ++v)
      worst_abs = std::max(worst_abs, std::abs(d[v] - great_circle(sphere.vertices[source], sphere.vertices[v])));
    INFO("source " << source << ": mean relative error " << e.mean_relative << ", max beyond 0.5 " << far.max_relative
                   << ", max absolute " << worst_abs);
    CHECK(d[source] == 0.0);
    CHECK(e.mean_relative < 0.02);
    CHECK(far.max_relative < 0.05);
    CHECK(worst_abs < 0.05);  // 1.6% of the geodesic diameter pi
  }
}

TEST_CASE("heat geodesics stay accurate along a tube 1300 edge lengths long", "[geodesic]") {
  // Capsule of radius 0.05 and length 60 (mean edge ~0.045). CGAL's heat kernel underflows after
  // ~700 edge lengths (it returns DBL_MAX); the solver clamps by the edge-path distance.
  const double rho = 0.05, length = 60;
  const TriangleMesh tube = sfx::testing::capsule(rho, length, 8, 2, 1200);
  const MeshGeodesicSolver solver(tube, GeodesicMethod::heat);
  const std::vector<double> d = solver.distances_from(VertexId{0});  // the pole at z = -L/2 - rho
  double worst = 0;
  for (std::size_t v = 0; v < tube.vertex_count(); ++v) {
    const double along = tube.vertices[v].z + length / 2;
    if (along < rho) continue;  // on the first hemisphere
    const double truth = kPi / 2 * rho + along;
    worst = std::max(worst, std::abs(d[v] - truth) / truth);
  }
  INFO("worst relative error " << worst);
  CHECK(worst < 0.05);
}

TEST_CASE("dijkstra geodesics are an upper bound with a larger error", "[geodesic]") {
  const TriangleMesh sphere = sfx::testing::icosphere(3);
  const MeshGeodesicSolver exact(sphere, GeodesicMethod::exact), dijkstra(sphere, GeodesicMethod::dijkstra);
  const std::vector<double> de = exact.distances_from(VertexId{5}), dd = dijkstra.distances_from(VertexId{5});
  for (std::size_t v = 0; v < sphere.vertex_count(); ++v) REQUIRE(dd[v] >= de[v] - 1e-9);
  const ErrorStats ee = sphere_error(sphere, 5, de), ed = sphere_error(sphere, 5, dd);
  INFO("exact mean " << ee.mean_relative << ", dijkstra mean " << ed.mean_relative << " max " << ed.max_relative);
  CHECK(ed.mean_relative > 10 * ee.mean_relative);
  CHECK(ed.mean_relative > 0.01);  // edge paths zigzag: several percent longer on average
  // 2/sqrt(3) - 1 = 15% on a regular planar grid; the icosphere's grid is distorted near its
  // twelve 5-valent vertices.
  CHECK(ed.max_relative < 0.3);
}

TEST_CASE("multi-source distances are the minimum over the sources", "[geodesic]") {
  const TriangleMesh sphere = sfx::testing::icosphere(4);
  const std::vector<VertexId> sources{0, 3, 100};
  const MeshGeodesicSolver reference(sphere, GeodesicMethod::exact);
  std::vector<double> truth(sphere.vertex_count(), 1e300);
  for (VertexId s : sources) {
    const std::vector<double> d = reference.distances_from(s);
    for (std::size_t v = 0; v < d.size(); ++v) truth[v] = std::min(truth[v], d[v]);
  }
  for (auto method : {GeodesicMethod::exact, GeodesicMethod::dijkstra, GeodesicMethod::heat}) {
    const MeshGeodesicSolver solver(sphere, method);
    const std::vector<double> multi = solver.distances_from(sources);
    std::vector<double> expected(sphere.vertex_count(), 1e300);
    for (VertexId s : sources) {
      const std::vector<double> d = solver.distances_from(s);
      for (std::size_t v = 0; v < d.size(); ++v) expected[v] = std::min(expected[v], d[v]);
    }
    double worst = 0, worst_truth = 0, mean_truth = 0;
    for (std::size_t v = 0; v < multi.size(); ++v) {
      worst = std::max(worst, std::abs(multi[v] - expected[v]));
      worst_truth = std::max(worst_truth, std::abs(multi[v] - truth[v]));
      mean_truth += std::abs(multi[v] - truth[v]) / static_cast<double>(multi.size());
    }
    INFO(to_string(method) << ": worst difference to the min of single solves " << worst << ", to exact " << worst_truth
                           << " (mean " << mean_truth << ")");
    for (VertexId s : sources) CHECK(multi[s] == 0.0);
    // Rigorous bounds of the geodesic distance: Euclidean below, edge paths above.
    const std::vector<double> edge_paths = MeshGeodesicSolver(sphere, GeodesicMethod::dijkstra).distances_from(sources);
    std::size_t outside = 0;
    for (std::size_t v = 0; v < multi.size(); ++v) {
      double euclidean = 1e300;
      for (VertexId s : sources) euclidean = std::min(euclidean, distance(sphere.vertices[v], sphere.vertices[s]));
      outside += multi[v] < euclidean * (1 - 1e-12) || multi[v] > edge_paths[v] * (1 + 1e-12);
    }
    CHECK(outside == 0);
    if (method == GeodesicMethod::heat) {
      // One diffusion from all sources: the potentials at the sources differ by the method's
      // error, which CGAL's min over sources turns into an error of the same size.
      CHECK(worst_truth < 0.1);
      CHECK(mean_truth < 0.02);
    } else {
      CHECK(worst < 1e-9);
    }
  }
}

TEST_CASE("geodesic solver rejects bad meshes and bad queries with specific errors", "[geodesic]") {
  const TriangleMesh sphere = sfx::testing::icosphere(1);
  SECTION("two components") {
    TriangleMesh two = sphere;
    const auto offset = static_cast<VertexId>(two.vertex_count());
    for (const Vec3& p : sphere.vertices) two.vertices.push_back(p + Vec3(3, 0, 0));
    for (Triangle t : sphere.triangles) two.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    CHECK_THROWS_WITH(MeshGeodesicSolver(two, GeodesicMethod::heat), Catch::Contains("several components"));
  }
  SECTION("unused vertex") {
    TriangleMesh m = sphere;
    m.vertices.push_back({5, 5, 5});
    CHECK_THROWS_AS(MeshGeodesicSolver(m, GeodesicMethod::dijkstra), MeshError);
    CHECK_THROWS_WITH(
        MeshGeodesicSolver(m, GeodesicMethod::dijkstra),
        Catch::Contains("vertex " + std::to_string(m.vertex_count() - 1)) && Catch::Contains("belongs to no triangle"));
  }
  SECTION("index out of range") {
    TriangleMesh m = sphere;
    m.triangles[7][1] = 999;
    CHECK_THROWS_WITH(MeshGeodesicSolver(m, GeodesicMethod::exact),
                      Catch::Contains("triangle 7") && Catch::Contains("vertex 999"));
  }
  SECTION("inconsistent orientation") {
    TriangleMesh m = sphere;
    std::swap(m.triangles[4][1], m.triangles[4][2]);
    CHECK_THROWS_AS(MeshGeodesicSolver(m, GeodesicMethod::heat), MeshError);
    CHECK_THROWS_WITH(MeshGeodesicSolver(m, GeodesicMethod::heat), Catch::Contains("oriented 2-manifold"));
  }
  SECTION("empty mesh") { CHECK_THROWS_AS(MeshGeodesicSolver(TriangleMesh{}, GeodesicMethod::heat), MeshError); }
  SECTION("bad queries") {
    const MeshGeodesicSolver solver(sphere, GeodesicMethod::dijkstra);
    CHECK_THROWS_WITH(solver.distances_from(std::vector<VertexId>{}), Catch::Contains("at least one source"));
    CHECK_THROWS_WITH(solver.distances_from(VertexId{42}), Catch::Contains("source vertex 42 is out of range"));
  }
}

TEST_CASE("farthest-point sampling starts farthest from the barycenter and is a prefix sequence", "[geodesic]") {
  const TriangleMesh capsule = sfx::testing::renormalize(sfx::testing::deformed(sfx::testing::capsule(0.3, 2.0)));
  const MeshGeodesicSolver solver(capsule, GeodesicMethod::heat);
  std::vector<std::vector<double>> fields;
  const std::vector<VertexId> s16 = farthest_point_samples(solver, 16, &fields);
  REQUIRE(s16.size() == 16);
  REQUIRE(fields.size() == 16);
  CHECK(s16[0] == farthest_from_barycenter(capsule));
  // The second sample is the far tip: the capsule's ends are at opposite signs of its long axis.
  const Vec3 a = capsule.vertices[s16[0]], b = capsule.vertices[s16[1]];
  CHECK(distance(a, b) > 1.8);
  for (std::size_t i = 0; i < s16.size(); ++i) {
    CHECK(fields[i][s16[i]] == 0.0);
    for (std::size_t j = 0; j < i; ++j) CHECK(s16[i] != s16[j]);
  }
  // Each new sample maximizes the distance to the previous ones.
  for (std::size_t i = 1; i < s16.size(); ++i) {
    std::vector<double> nearest(capsule.vertex_count(), 1e300);
    for (std::size_t j = 0; j < i; ++j)
      for (std::size_t v = 0; v < nearest.size(); ++v) nearest[v] = std::min(nearest[v], fields[j][v]);
    CHECK(nearest[s16[i]] == Approx(*std::max_element(nearest.begin(), nearest.end())));
  }
  const std::vector<VertexId> s8 = farthest_point_samples(solver, 8);
  CHECK(std::equal(s8.begin(), s8.end(), s16.begin()));

  const TriangleMesh tiny = sfx::testing::icosphere(0);
  const MeshGeodesicSolver tiny_solver(tiny, GeodesicMethod::dijkstra);
  CHECK(farthest_point_samples(tiny_solver, 100).size() == 12);
  CHECK(farthest_point_samples(tiny_solver, 0).empty());
}

TEST_CASE("farthest-point samples do not depend on the vertex order", "[geodesic]") {
  const TriangleMesh mesh = sfx::testing::renormalize(sfx::testing::deformed(sfx::testing::capsule(0.3, 1.0)));
  std::vector<VertexId> perm(mesh.vertex_count());  // new id of each old vertex
  std::iota(perm.begin(), perm.end(), VertexId{0});
  std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
  TriangleMesh shuffled = mesh;
  for (std::size_t v = 0; v < perm.size(); ++v) shuffled.vertices[perm[v]] = mesh.vertices[v];
  for (auto& t : shuffled.triangles)
    for (auto& v : t) v = perm[v];
  for (auto method : {GeodesicMethod::heat, GeodesicMethod::dijkstra}) {
    const std::vector<VertexId> a = farthest_point_samples(MeshGeodesicSolver(mesh, method), 24);
    const std::vector<VertexId> b = farthest_point_samples(MeshGeodesicSolver(shuffled, method), 24);
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) CHECK(perm[a[i]] == b[i]);
  }
}

TEST_CASE("integral geodesic distance on a capsule: tips maximal, middle minimal", "[geodesic][f3]") {
  const TriangleMesh capsule = sfx::testing::renormalize(sfx::testing::capsule(0.25, 2.0, 32, 8, 32));
  const ScalarField f = integral_geodesic_distance(capsule, 32, GeodesicMethod::heat);
  REQUIRE(f.size() == capsule.vertex_count());
  CHECK(*std::min_element(f.values.begin(), f.values.end()) == 0.0);
  CHECK(*std::max_element(f.values.begin(), f.values.end()) == 1.0);
  const auto vmax = std::max_element(f.values.begin(), f.values.end()) - f.values.begin();
  const auto vmin = std::min_element(f.values.begin(), f.values.end()) - f.values.begin();
  // After normalization the capsule spans z in [-1, 1]; tips at |z| = 1, the waist at z = 0.
  CHECK(std::abs(capsule.vertices[vmax].z) > 0.97);
  CHECK(std::abs(capsule.vertices[vmin].z) < 0.1);
  // f3 grows with |z| (it is a function of the geodesic distance from the waist).
  std::vector<std::pair<double, double>> zf;
  for (std::size_t v = 0; v < f.size(); ++v) zf.push_back({std::abs(capsule.vertices[v].z), f[v]});
  std::sort(zf.begin(), zf.end());
  std::size_t inversions = 0;
  for (std::size_t i = 1; i < zf.size(); ++i) inversions += zf[i].second < zf[i - 1].second - 0.02;
  CHECK(inversions == 0);
  // Both tips are close to the maximum.
  double top = 0, bottom = 0;
  for (std::size_t v = 0; v < f.size(); ++v) {
    if (capsule.vertices[v].z > 0.99) top = std::max(top, f[v]);
    if (capsule.vertices[v].z < -0.99) bottom = std::max(bottom, f[v]);
  }
  CHECK(top > 0.97);
  CHECK(bottom > 0.97);
}

TEST_CASE("integral geodesic distance of a shape whose vertices are all alike is constant, not rescaled noise",
          "[geodesic][f3]") {
  // Regular octahedron: along edges every vertex sees distances {0, 1, 1, 1, 1, 2} (x sqrt 2), so
  // f is one value up to summation order; rescaled to [0, 1] that noise once made 31 graph nodes.
  TriangleMesh octa;
  octa.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  octa.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  const ScalarField f = integral_geodesic_distance(octa, 6, GeodesicMethod::dijkstra);
  for (std::size_t v = 0; v < f.size(); ++v) CHECK(f[v] == 0.0);
  // A real spread is still rescaled onto [0, 1]: stretch one axis.
  octa.vertices[4].z = 1.5;
  octa.vertices[5].z = -1.5;
  const ScalarField g = integral_geodesic_distance(octa, 6, GeodesicMethod::dijkstra);
  CHECK(*std::min_element(g.values.begin(), g.values.end()) == 0.0);
  CHECK(*std::max_element(g.values.begin(), g.values.end()) == 1.0);
}

TEST_CASE("integral geodesic distance of a sphere is constant in every pose, not its discretization noise",
          "[geodesic][f3]") {
  // The 48-sample estimate varies by ~0.6% over a sphere; rescaled to [0, 1] that noise gave G^f
  // 69 nodes in one pose and 233 in another.
  const TriangleMesh sphere = sfx::testing::icosphere(4);
  TriangleMesh turned = sphere;
  for (Vec3& p : turned.vertices) p = Vec3{0.6 * p.x - 0.8 * p.z, p.y, 0.8 * p.x + 0.6 * p.z} * 3.7 + Vec3{1, 2, 3};
  for (const TriangleMesh* mesh : {&sphere, static_cast<const TriangleMesh*>(&turned)}) {
    const ScalarField f = integral_geodesic_distance(sfx::testing::normalize_copy(*mesh), 48, GeodesicMethod::heat);
    CHECK(*std::max_element(f.values.begin(), f.values.end()) == 0.0);
  }
  // A capsule twice as long as wide is far from constant and still spans [0, 1].
  const ScalarField g = integral_geodesic_distance(sfx::testing::normalize_copy(sfx::testing::capsule(0.5, 1.0)), 48,
                                                   GeodesicMethod::heat);
  CHECK(*std::max_element(g.values.begin(), g.values.end()) == 1.0);
}

TEST_CASE("integral geodesic distance converges as the samples grow", "[geodesic][f3]") {
  const TriangleMesh star = sfx::testing::renormalize(sfx::testing::deformed(sfx::testing::star(4, 0.07)));
  const ScalarField ref = integral_geodesic_distance(star, 256, GeodesicMethod::heat);
  double previous = 1;
  for (std::size_t k : {8, 32, 128}) {
    const ScalarField f = integral_geodesic_distance(star, k, GeodesicMethod::heat);
    double worst = 0;
    for (std::size_t v = 0; v < f.size(); ++v) worst = std::max(worst, std::abs(f[v] - ref[v]));
    INFO(k << " samples: max |f - f_256| = " << worst);
    CHECK(worst < previous);
    previous = worst;
  }
  CHECK(previous < 0.03);
  CHECK_THROWS_AS(integral_geodesic_distance(star, 0), ConfigError);
}
