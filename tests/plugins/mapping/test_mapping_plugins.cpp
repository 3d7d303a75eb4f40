// The four mapping-function plugins through the built-in registration: schemas, analytic values,
// invariance under similarity transforms.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include <sfx/error.hpp>
#include <sfx/geodesic/geodesic.hpp>
#include <sfx/geodesic_solver.hpp>
#include <sfx/geometry/mesh_context.hpp>
#include <sfx/plugin.hpp>

#include "mapping_support.hpp"
#include "support/shapes.hpp"

using namespace sfx;
using sfx::testing::make_builtin_mapping;

namespace {

const char* const kMappings[] = {"barycenter-distance", "bounding-sphere-distance", "integral-geodesic",
                                 "curvature-geodesic"};

// Square pyramid: base square [-1, 1]^2 at z = 0, apex (0, 0, h). Outward orientation.
TriangleMesh pyramid(double h) {
  TriangleMesh m;
  m.vertices = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {0, 0, h}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  return m;
}

TriangleMesh box(double a, double b, double c, const Vec3& corner) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back(corner + Vec3((i & 1) ? a : 0, (i & 2) ? b : 0, (i & 4) ? c : 0));
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

double max_abs_difference(const ScalarField& a, const ScalarField& b) {
  double worst = 0;
  for (std::size_t v = 0; v < a.size(); ++v) worst = std::max(worst, std::abs(a[v] - b[v]));
  return worst;
}

}  // namespace

TEST_CASE("the four mapping plugins are registered with documented schemas", "[mapping][plugins]") {
  const sfx::testing::CollectingRegistrar& registrar = sfx::testing::builtin_plugins();
  for (const char* name : kMappings) {
    const PluginDescriptor* d = registrar.find(name);
    REQUIRE(d != nullptr);
    CHECK(d->kind() == PluginKind::mapping);
    // Bumped when the values change (cache keys hold the version): f3 1.1.0 turns rounding-level
    // spreads into a constant.
    const bool geodesic = std::string(name) == "integral-geodesic" || std::string(name) == "curvature-geodesic";
    CHECK(d->version == (geodesic ? "1.1.0" : "1.0.0"));
  }
  for (const std::string& name : registrar.names(PluginKind::mapping)) {  // every mapping plugin
    INFO(name);
    const PluginDescriptor* d = registrar.find(PluginKind::mapping, name);
    CHECK_THAT(d->doc, Catch::Contains("nvariance"));
    CHECK_FALSE(d->summary.empty());
    for (const ParamSpec& p : d->params) CHECK_FALSE(p.doc.empty());
  }
  CHECK(registrar.find("barycenter-distance")->params.empty());
  CHECK(registrar.find("bounding-sphere-distance")->params.empty());

  const auto& f3 = registrar.find("integral-geodesic")->params;
  REQUIRE(f3.size() == 2);
  CHECK(f3[0].name == "samples");
  CHECK(f3[0].type == ParamType::integer);
  CHECK(f3[0].min == 1.0);
  CHECK(f3[1].name == "geodesic");
  CHECK(f3[1].type == ParamType::choice);
  CHECK(std::get<std::string>(f3[1].default_value) == "heat");
  CHECK(f3[1].choices == std::vector<std::string>{"heat", "exact", "dijkstra"});

  const auto& f4 = registrar.find("curvature-geodesic")->params;
  REQUIRE(f4.size() == 3);
  CHECK(f4[0].name == "scale");
  CHECK(f4[1].name == "threshold");
  CHECK(f4[2].name == "geodesic");
  for (const ParamSpec& p : {f4[0], f4[1]}) {
    CHECK(p.type == ParamType::real);
    REQUIRE(p.min.has_value());
    CHECK(*p.min > 0);  // 0 would be rejected by protrusion_tips
  }
  CHECK(*f4[1].max <= 1.0);
}

TEST_CASE("a plugin given an unknown geodesic method says which ones exist", "[mapping][plugins]") {
  Params p;
  p.set("geodesic", std::string("fast"));
  CHECK_THROWS_WITH(make_builtin_mapping("integral-geodesic", p),
                    Catch::Contains("'fast'") && Catch::Contains("heat, exact or dijkstra"));
  CHECK_THROWS_AS(make_builtin_mapping("curvature-geodesic", p), ConfigError);
}

TEST_CASE("barycenter distance is constant on a sphere", "[mapping][f1]") {
  const TriangleMesh sphere = sfx::testing::icosphere(4);
  const ScalarField f = make_builtin_mapping("barycenter-distance")->evaluate(sphere);
  REQUIRE(f.size() == sphere.vertex_count());
  for (double x : f.values) CHECK(x == Approx(1.0).margin(1e-9));
}

TEST_CASE("barycenter and bounding-sphere distances on a box and a pyramid", "[mapping][f1][f2]") {
  const auto f1 = make_builtin_mapping("barycenter-distance");
  const auto f2 = make_builtin_mapping("bounding-sphere-distance");
  SECTION("box: both centres are the box centre, every corner at half the diagonal") {
    const TriangleMesh b = box(1, 2, 3, {5, -1, 2});
    const double half_diagonal = std::sqrt(1 + 4 + 9) / 2;
    for (const auto* f : {f1.get(), f2.get()})
      for (double x : f->evaluate(b).values) CHECK(x == Approx(half_diagonal).epsilon(1e-12));
  }
  SECTION("pyramid of height 3: the two centres differ") {
    const double h = 3;
    const TriangleMesh p = pyramid(h);
    // Minimal enclosing sphere through apex and base corners: centre (0, 0, z0), z0 = (h^2 - 2) / 2h.
    const double z0 = (h * h - 2) / (2 * h), radius = h - z0;
    for (double x : f2->evaluate(p).values) CHECK(x == Approx(radius).epsilon(1e-9));
    // Surface barycenter: base (area 4, centroid z = 0) and four faces of area sqrt(h^2 + 1)
    // with centroid z = h / 3.
    const double side = std::sqrt(h * h + 1), zb = 4 * side * (h / 3) / (4 + 4 * side);
    const ScalarField g = f1->evaluate(p);
    CHECK(g[4] == Approx(h - zb).epsilon(1e-12));
    for (int v = 0; v < 4; ++v) CHECK(g[v] == Approx(std::sqrt(2 + zb * zb)).epsilon(1e-12));
  }
}

TEST_CASE("integral geodesic plugin honours its parameters", "[mapping][f3]") {
  const TriangleMesh capsule = sfx::testing::renormalize(sfx::testing::capsule(0.25, 2.0, 24, 6, 16));
  const ScalarField a = make_builtin_mapping("integral-geodesic")->evaluate(capsule);
  Params p;
  p.set("geodesic", std::string("dijkstra"));
  p.set("samples", std::int64_t{8});
  const ScalarField b = make_builtin_mapping("integral-geodesic", p)->evaluate(capsule);
  for (const ScalarField* f : {&a, &b}) {
    REQUIRE(f->size() == capsule.vertex_count());
    CHECK(*std::min_element(f->values.begin(), f->values.end()) == 0.0);
    CHECK(*std::max_element(f->values.begin(), f->values.end()) == 1.0);
  }
  // Different geodesics and samples give a different (but similar) field.
  const double d = max_abs_difference(a, b);
  CHECK(d > 1e-6);
  CHECK(d < 0.25);
}

TEST_CASE("every mapping is invariant under similarity transforms", "[mapping][invariance]") {
  // Thin arms so that f4 finds all five tips; deformed so that no symmetry makes sampling or
  // tip choice a tie.
  const TriangleMesh base = sfx::testing::deformed(sfx::testing::star(5, 0.045, 0.5, 0.12, 1.5));
  const TriangleMesh reference = sfx::testing::renormalize(base);
  for (const char* name : kMappings) {
    const auto f = make_builtin_mapping(name);
    const ScalarField expected = f->evaluate(reference);
    REQUIRE(expected.size() == reference.vertex_count());
    if (std::string(name) == "curvature-geodesic")
      CHECK(std::count(expected.values.begin(), expected.values.end(), 0.0) == 5);  // one zero per tip
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const TriangleMesh moved =
          sfx::testing::renormalize(sfx::testing::transformed(base, sfx::testing::random_similarity(seed)));
      const ScalarField got = f->evaluate(moved);
      const double worst = max_abs_difference(expected, got);
      INFO(name << ", seed " << seed << ": max |f - f_moved| = " << worst);
      CHECK(worst < 1e-6);
    }
  }
}

namespace {

// A MeshContext that counts how often each shared object is made, over the framework's own.
class CountingContext final : public MeshContext {
 public:
  explicit CountingContext(const TriangleMesh& mesh) : inner_(mesh) {}
  const std::array<Vec3, 6>& box_face_centers() const override { return inner_.box_face_centers(); }
  std::shared_ptr<const void> shared_object(const std::string& key, const std::type_info& type,
                                            const std::function<std::shared_ptr<const void>()>& make) const override {
    return inner_.shared_object(key, type, [&] {
      ++made[key];
      return make();
    });
  }
  mutable std::map<std::string, int> made;

 private:
  LazyMeshContext inner_;
};

}  // namespace

TEST_CASE("f3 and f4 share one geodesic solver through the mesh context, with bit-identical fields",
          "[mapping][f3][f4]") {
  const TriangleMesh mesh = sfx::testing::renormalize(sfx::testing::deformed(sfx::testing::star(4, 0.08)));
  for (const char* method : {"heat", "dijkstra"}) {
    INFO("geodesic: " << method);
    Params p;
    p.set("geodesic", std::string(method));
    Params p3 = p;
    p3.set("samples", std::int64_t{12});
    const auto f3 = make_builtin_mapping("integral-geodesic", p3);
    const auto f4 = make_builtin_mapping("curvature-geodesic", p);
    const CountingContext context(mesh);
    // f4 runs on the solver after f3's 12 queries: queries leave no state behind.
    const ScalarField a3 = f3->evaluate_in(mesh, context), a4 = f4->evaluate_in(mesh, context);
    CHECK(a3.values == f3->evaluate(mesh).values);
    CHECK(a4.values == f4->evaluate(mesh).values);
    REQUIRE(context.made.size() == 1);
    CHECK(context.made.begin()->first == std::string("sfx.geodesic-solver/") + method);
    CHECK(context.made.begin()->second == 1);
  }
  // The two methods are different objects under different keys.
  const CountingContext context(mesh);
  Params dijkstra;
  dijkstra.set("geodesic", std::string("dijkstra"));
  make_builtin_mapping("curvature-geodesic")->evaluate_in(mesh, context);
  make_builtin_mapping("curvature-geodesic", dijkstra)->evaluate_in(mesh, context);
  CHECK(context.made.size() == 2);
}

TEST_CASE("a mapping plugin that does not use the context gives the same field through evaluate_in",
          "[mapping][plugins]") {
  const TriangleMesh mesh = sfx::testing::renormalize(sfx::testing::deformed(sfx::testing::icosphere(2)));
  const LazyMeshContext context(mesh);
  for (const char* name : {"barycenter-distance", "bounding-sphere-distance"}) {
    const auto f = make_builtin_mapping(name);
    CHECK(f->evaluate_in(mesh, context).values == f->evaluate(mesh).values);
  }
}

TEST_CASE("the SDK's geodesic solver is the framework's, one per mesh and method in a context", "[mapping][geodesic]") {
  const TriangleMesh mesh = sfx::testing::renormalize(sfx::testing::deformed(sfx::testing::icosphere(2)));
  const std::vector<VertexId> sources = {0, 7};
  const std::unique_ptr<MeshContext> context = make_mesh_context(mesh);
  for (const std::string& name : geodesic_method_names()) {
    INFO(name);
    const GeodesicMethod method = parse_geodesic_method(name);
    const std::unique_ptr<GeodesicSolver> solver = make_geodesic_solver(mesh, method);
    CHECK(solver->method() == method);
    CHECK(&solver->mesh() == &mesh);
    const std::vector<double> expected = MeshGeodesicSolver(mesh, method).distances_from(sources);
    CHECK(solver->distances_from(sources) == expected);
    const auto shared = shared_geodesic_solver(*context, mesh, method);
    CHECK(shared == shared_geodesic_solver(*context, mesh, method));
    CHECK(shared->distances_from(sources) == expected);
    CHECK(shared->distances_from(VertexId{7}) == MeshGeodesicSolver(mesh, method).distances_from(VertexId{7}));
  }
  CHECK(shared_geodesic_solver(*context, mesh, GeodesicMethod::heat) !=
        shared_geodesic_solver(*context, mesh, GeodesicMethod::dijkstra));
  CHECK_THROWS_AS(make_geodesic_solver(TriangleMesh{}, GeodesicMethod::heat), MeshError);
}
