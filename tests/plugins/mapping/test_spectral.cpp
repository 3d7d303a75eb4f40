// The Laplace spectrum of sfx/laplace_spectrum.hpp and the three spectral mapping plugins
// (auto-diffusion, heat-kernel-signature, laplace-eigenfunction): the sphere's spectrum, invariance
// under similarities and a near-isometric bend, sharing through the mesh context, determinism
// across threads, and eigensolver failures as PluginError.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <sfx/error.hpp>
#include <sfx/geometry/mesh_context.hpp>
#include <sfx/graph/skeleton.hpp>
#include <sfx/laplace_spectrum.hpp>
#include <sfx/persistence/distances.hpp>
#include <sfx/persistence/persistence.hpp>
#include <sfx/plugin.hpp>

#include "mapping_support.hpp"
#include "support/shapes.hpp"

using namespace sfx;
using sfx::testing::make_builtin_mapping;

namespace {

const char* const kSpectral[] = {"auto-diffusion", "heat-kernel-signature", "laplace-eigenfunction"};

double max_abs_difference(const ScalarField& a, const ScalarField& b) {
  double worst = 0;
  for (std::size_t v = 0; v < a.size(); ++v) worst = std::max(worst, std::abs(a[v] - b[v]));
  return worst;
}

double correlation(const ScalarField& a, const ScalarField& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t v = 0; v < a.size(); ++v) ma += a[v] / n, mb += b[v] / n;
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t v = 0; v < a.size(); ++v) {
    ab += (a[v] - ma) * (b[v] - mb);
    aa += (a[v] - ma) * (a[v] - ma);
    bb += (b[v] - mb) * (b[v] - mb);
  }
  return ab / std::sqrt(aa * bb);
}

// The same field rescaled to [0, 1] (for comparing a mapping that is not rescaled itself).
ScalarField unit_range(ScalarField f) {
  const auto [lo, hi] = std::minmax_element(f.values.begin(), f.values.end());
  const double min = *lo, range = *hi - *lo;
  for (double& x : f.values) x = (x - min) / range;
  return f;
}

Params with_int(const std::string& name, std::int64_t value, Params p = {}) {
  p.set(name, value);
  return p;
}

Params with_real(const std::string& name, double value, Params p = {}) {
  p.set(name, value);
  return p;
}

// Bends a capsule lying along z onto a circular arc of radius `bend_radius` in the xz plane: the
// axis keeps its length; a point at distance x from it in the bend plane is stretched along the
// axis by (bend_radius - x) / bend_radius (a near-isometry for a thin capsule).
TriangleMesh bent(const TriangleMesh& capsule, double bend_radius) {
  TriangleMesh out = capsule;
  for (Vec3& p : out.vertices) {
    const double theta = p.z / bend_radius, r = bend_radius - p.x;
    p = Vec3(bend_radius - r * std::cos(theta), p.y, r * std::sin(theta));
  }
  return out;
}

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

TEST_CASE("the three spectral mapping plugins are registered with documented schemas", "[mapping][spectral]") {
  sfx::testing::CollectingRegistrar registrar;
  sfx::testing::register_builtin_plugins(registrar);
  for (const char* name : kSpectral) {
    const PluginDescriptor* d = registrar.find(name);
    REQUIRE(d != nullptr);
    CHECK(d->kind() == PluginKind::mapping);
    CHECK(d->version == "1.0.0");
    CHECK_THAT(d->doc, Catch::Contains("nvariances") && Catch::Contains("scale invariant") &&
                           Catch::Contains("isometric bending"));
    CHECK_FALSE(d->summary.empty());
    for (const ParamSpec& p : d->params) CHECK_FALSE(p.doc.empty());
    // The same default count everywhere, so that default instances share one eigensolve.
    const auto eigenpairs =
        std::find_if(d->params.begin(), d->params.end(), [](const ParamSpec& p) { return p.name == "eigenpairs"; });
    REQUIRE(eigenpairs != d->params.end());
    CHECK(std::get<std::int64_t>(eigenpairs->default_value) == 40);
  }
  CHECK(std::get<double>(registrar.find("auto-diffusion")->params[0].default_value) == 0.25);
  CHECK_THAT(registrar.find("laplace-eigenfunction")->doc, Catch::Contains("simple") && Catch::Contains("basis"));
}

TEST_CASE("the unit sphere's first 16 Laplace eigenvalues are l (l + 1) with multiplicity 2l + 1",
          "[mapping][spectral][spectrum]") {
  const TriangleMesh sphere = sfx::testing::icosphere(4, 1.0);  // 2562 vertices
  REQUIRE(sphere.vertex_count() == 2562);
  const LaplaceSpectrum s = laplace_spectrum(sphere, 16);
  REQUIRE(s.count() == 16);
  CHECK(s.area == Approx(4 * M_PI).epsilon(0.01));
  CHECK(std::abs(s.eigenvalues[0]) < 1e-8);
  std::size_t i = 1;
  for (int l = 1; l <= 3; ++l)
    for (int m = 0; m < 2 * l + 1; ++m, ++i) {
      INFO("lambda_" << i << " = " << s.eigenvalues[static_cast<Eigen::Index>(i)] << ", l = " << l);
      CHECK(s.eigenvalues[static_cast<Eigen::Index>(i)] == Approx(l * (l + 1)).epsilon(0.01));
    }
  REQUIRE(i == 16);
  for (Eigen::Index j = 1; j < 16; ++j) CHECK(s.eigenvalues[j] >= s.eigenvalues[j - 1]);
  // M-orthonormal, and phi_0 is the constant 1 / sqrt(area).
  const Eigen::MatrixXd gram = s.eigenvectors.transpose() * s.mass.asDiagonal() * s.eigenvectors;
  CHECK((gram - Eigen::MatrixXd::Identity(16, 16)).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((s.eigenvectors.col(0).cwiseAbs().array() - 1 / std::sqrt(s.area)).abs().maxCoeff() < 1e-8);
  // Residuals of L phi = lambda M phi.
  const CotanLaplacian op = cotan_laplacian(sphere);
  CHECK(op.clamped_triangles == 0);
  for (Eigen::Index j = 0; j < 16; ++j) {
    const Eigen::VectorXd r =
        op.stiffness * s.eigenvectors.col(j) - s.eigenvalues[j] * op.mass.cwiseProduct(s.eigenvectors.col(j));
    CHECK(r.norm() < 1e-7 * (1 + s.eigenvalues[j]));
  }
}

TEST_CASE("copies of a repeated eigenvalue that one Lanczos run misses are found by deflation",
          "[mapping][spectral][spectrum]") {
  // With 9 eigenpairs on a 642-vertex sphere, Lanczos alone converged (measured) to 0, 2 x3, 6 x2,
  // 12 x2 and 19.5: the inertia count below 19.5 finds 8 eigenvalues missing (three 6s, five 12s).
  const LaplaceSpectrum s = laplace_spectrum(sfx::testing::icosphere(3, 1.0), 9);
  const double expected[] = {0, 2, 2, 2, 6, 6, 6, 6, 6};
  for (Eigen::Index i = 0; i < 9; ++i) CHECK(s.eigenvalues[i] == Approx(expected[i]).epsilon(0.01).margin(1e-8));
  const Eigen::MatrixXd gram = s.eigenvectors.transpose() * s.mass.asDiagonal() * s.eigenvectors;
  CHECK((gram - Eigen::MatrixXd::Identity(9, 9)).cwiseAbs().maxCoeff() < 1e-9);
  // No deflation allowed: the incompleteness is an error, not a silent gap.
  LaplaceSpectrumOptions no_deflation;
  no_deflation.max_deflations = 0;
  CHECK_THROWS_WITH(
      laplace_spectrum(sfx::testing::icosphere(3, 1.0), 9, no_deflation),
      Catch::Contains("eigensolver missed") && Catch::Contains("(repeated ones)") && Catch::Contains("642 vertices"));
}

TEST_CASE("the Lanczos and the dense path give the same spectrum; eigenvalues scale as 1 / length^2",
          "[mapping][spectral][spectrum]") {
  const TriangleMesh mesh = sfx::testing::deformed(sfx::testing::icosphere(2), 0.05);  // 162 vertices
  const LaplaceSpectrum lanczos = laplace_spectrum(mesh, 30);                          // 162 >= 3 * 30 + 1: Spectra
  const LaplaceSpectrum dense = laplace_spectrum(mesh, 60);                            // 162 < 3 * 60 + 1: dense
  for (Eigen::Index i = 0; i < 30; ++i)
    CHECK(lanczos.eigenvalues[i] == Approx(dense.eigenvalues[i]).epsilon(1e-8).margin(1e-9));
  // phi_1..phi_29 agree up to sign (the deformation makes the eigenvalues simple).
  for (Eigen::Index i = 1; i < 30; ++i) {
    const double c = std::abs(lanczos.eigenvectors.col(i).dot(dense.mass.cwiseProduct(dense.eigenvectors.col(i))));
    CHECK(c == Approx(1.0).epsilon(1e-6));
  }
  sfx::testing::Similarity twice;
  twice.scale = 2.0;
  const LaplaceSpectrum scaled = laplace_spectrum(sfx::testing::transformed(mesh, twice), 30);
  for (Eigen::Index i = 1; i < 30; ++i)
    CHECK(scaled.eigenvalues[i] == Approx(lanczos.eigenvalues[i] / 4).epsilon(1e-8));
  CHECK(scaled.area == Approx(4 * lanczos.area).epsilon(1e-12));
}

TEST_CASE("degenerate triangles get bounded cotangents and keep L symmetric positive semi-definite",
          "[mapping][spectral][spectrum]") {
  // An octahedron whose vertex 0 is pushed onto the segment between two of its neighbours: the
  // triangles around it become needles and one has (almost) zero area.
  TriangleMesh m;
  m.vertices = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}, {5, 2, 1}, {5, 3, 2}, {5, 4, 3}, {5, 1, 4}};
  m.vertices[0] = Vec3(0.5, 0.5, 1e-12);  // on the edge between 1 and 2, up to 1e-12
  const CotanLaplacian op = cotan_laplacian(m);
  CHECK(op.clamped_triangles >= 1);
  const Eigen::MatrixXd l(op.stiffness);
  CHECK(l.allFinite());
  CHECK((l - l.transpose()).cwiseAbs().maxCoeff() < 1e-9 * l.cwiseAbs().maxCoeff());
  CHECK(l.rowwise().sum().cwiseAbs().maxCoeff() < 1e-9 * l.cwiseAbs().maxCoeff());
  CHECK(l.cwiseAbs().maxCoeff() < 1e5);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(l);
  CHECK(eig.eigenvalues().minCoeff() > -1e-9 * eig.eigenvalues().maxCoeff());
  CHECK((op.mass.array() > 0).all());
  const LaplaceSpectrum s = laplace_spectrum(m, 4);
  CHECK(s.eigenvalues.allFinite());
  CHECK(std::abs(s.eigenvalues[0]) < 1e-6 * s.eigenvalues[3]);
}

TEST_CASE("the spectral mappings on a sphere and a capsule", "[mapping][spectral]") {
  SECTION("the eigenspace sum of a sphere is constant, so laplace-eigenfunction is 0") {
    const TriangleMesh sphere = sfx::testing::renormalize(sfx::testing::icosphere(4));
    for (std::int64_t k : {1, 2, 5}) {
      const ScalarField f = make_builtin_mapping("laplace-eigenfunction", with_int("k", k))->evaluate(sphere);
      REQUIRE(f.size() == sphere.vertex_count());
      CHECK(*std::max_element(f.values.begin(), f.values.end()) == 0.0);
    }
    // A single eigenfunction of the eigenspace is far from constant.
    const LaplaceSpectrum s = laplace_spectrum(sphere, 10);
    const std::vector<double> single = weighted_eigenfunction_squares(s, 1, 2, {1.0});
    CHECK(rescale_spectral_field(single, kSpectralConstantSpread).values != std::vector<double>(single.size(), 0.0));
  }
  SECTION("on a capsule every mapping is largest at the two tips and least in the middle") {
    const TriangleMesh capsule = sfx::testing::renormalize(sfx::testing::capsule(0.2, 2.0, 24, 8, 32));
    std::size_t top = 0, bottom = 0, middle = 0;
    for (std::size_t v = 0; v < capsule.vertex_count(); ++v) {
      if (capsule.vertices[v].z > capsule.vertices[top].z) top = v;
      if (capsule.vertices[v].z < capsule.vertices[bottom].z) bottom = v;
      if (std::abs(capsule.vertices[v].z) < std::abs(capsule.vertices[middle].z)) middle = v;
    }
    for (const char* name : kSpectral) {
      INFO(name);
      const ScalarField f = make_builtin_mapping(name)->evaluate(capsule);
      CHECK(*std::min_element(f.values.begin(), f.values.end()) == 0.0);
      CHECK(f[top] > 0.95);
      CHECK(f[bottom] > 0.95);
      CHECK(f[middle] < 0.1);
    }
  }
}

TEST_CASE("the spectral mappings are invariant under similarity transforms", "[mapping][spectral][invariance]") {
  const TriangleMesh base = sfx::testing::deformed(sfx::testing::star(5, 0.07, 0.5, 0.15, 1.5));
  const TriangleMesh reference = sfx::testing::renormalize(base);
  const std::vector<std::pair<std::string, Params>> cases = {{"auto-diffusion", with_real("t", 2.0)},
                                                             {"heat-kernel-signature", {}},
                                                             {"laplace-eigenfunction", with_int("k", 4)}};
  for (const auto& [name, params] : cases) {
    const auto f = make_builtin_mapping(name, params);
    const ScalarField expected = f->evaluate(reference);
    REQUIRE(expected.size() == reference.vertex_count());
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const sfx::testing::Similarity similarity = sfx::testing::random_similarity(seed);
      // Through the framework's normalization, and (scale invariance of the definitions themselves)
      // without it.
      const ScalarField normalized =
          f->evaluate(sfx::testing::renormalize(sfx::testing::transformed(base, similarity)));
      const ScalarField raw = f->evaluate(sfx::testing::transformed(base, similarity));
      INFO(name << " " << params.canonical() << ", seed " << seed);
      CHECK(max_abs_difference(expected, normalized) < 1e-6);
      CHECK(max_abs_difference(expected, raw) < 1e-6);
    }
  }
}

TEST_CASE("the spectral mappings are nearly invariant under a near-isometric bend of a capsule",
          "[mapping][spectral][invariance]") {
  // Length 3.2 bent by 90 degrees: bend radius 2.04, so the surface stretches by at most r / R = 5%.
  const TriangleMesh straight_raw = sfx::testing::capsule(0.1, 3.0, 24, 8, 64);
  const double bend_radius = 3.2 / (M_PI / 2);
  const TriangleMesh straight = sfx::testing::renormalize(straight_raw);
  const TriangleMesh curved = sfx::testing::renormalize(bent(straight_raw, bend_radius));
  // The measuring function `mapping-value` makes the size function the persistence of f.
  sfx::testing::CollectingRegistrar registrar;
  sfx::testing::register_builtin_plugins(registrar);
  const auto measure = std::get<MeasuringFactory>(registrar.find("mapping-value")->factory)(Params{});
  const auto size_function_of = [&](const TriangleMesh& mesh, const ScalarField& f) {
    const SkeletalGraph graph = build_skeletal_graph(mesh, f);
    return sfx::size_function(graph, measure->evaluate({mesh, f, graph, nullptr}));
  };
  // The extrinsic f1 (rescaled to [0, 1] like the others) changes under the bend: the spectral
  // ones must change much less.
  const ScalarField f1_straight = unit_range(make_builtin_mapping("barycenter-distance")->evaluate(straight));
  const ScalarField f1_curved = unit_range(make_builtin_mapping("barycenter-distance")->evaluate(curved));
  const double f1_change = max_abs_difference(f1_straight, f1_curved);
  const double f1_distance =
      matching_distance(size_function_of(straight, f1_straight), size_function_of(curved, f1_curved));
  CHECK(f1_change > 0.1);
  for (const char* name : kSpectral) {
    const auto f = make_builtin_mapping(name);
    const ScalarField a = f->evaluate(straight), b = f->evaluate(curved);
    const double change = max_abs_difference(a, b), r = correlation(a, b);
    // Measured: ADF 0.0076 / 0.0033, HKS 0.042 / 0.020 (t = 0.25 sees the curvature the bend adds to
    // the tube), laplace-eigenfunction 0.0017 / 0; f1 0.14 / 0.011.
    const double distance = matching_distance(size_function_of(straight, a), size_function_of(curved, b));
    INFO(name << ": max |f - f_bent| = " << change << " (f1: " << f1_change << "), correlation " << r
              << ", matching distance of the size functions " << distance << " (f1: " << f1_distance << ")");
    CHECK(r > 0.99);
    CHECK(change < f1_change / 2);
    CHECK(distance < 0.03);
  }
}

TEST_CASE("the three plugins share one eigensolve per mesh and eigenpair count, with the same values",
          "[mapping][spectral][context]") {
  const TriangleMesh mesh = sfx::testing::renormalize(sfx::testing::deformed(sfx::testing::star(4, 0.08)));
  const CountingContext context(mesh);
  for (const char* name : kSpectral) {
    const auto f = make_builtin_mapping(name);
    CHECK(f->evaluate_in(mesh, context).values == f->evaluate(mesh).values);
  }
  make_builtin_mapping("auto-diffusion", with_real("t", 2.0))->evaluate_in(mesh, context);
  REQUIRE(context.made.size() == 1);
  CHECK(context.made.begin()->first == "sfx.laplace-spectrum/cotan-lumped/k=40");
  CHECK(context.made.begin()->second == 1);
  // Another count is another spectrum, under its own key.
  make_builtin_mapping("heat-kernel-signature", with_int("eigenpairs", 60))->evaluate_in(mesh, context);
  CHECK(context.made.size() == 2);
  CHECK(context.made.count(laplace_spectrum_key(60)) == 1);
}

TEST_CASE("the spectral mappings give bit-identical values whatever the thread count", "[mapping][spectral][threads]") {
  const TriangleMesh mesh = sfx::testing::renormalize(sfx::testing::deformed(sfx::testing::star(4, 0.08)));
  for (const char* name : kSpectral) {
    const auto f = make_builtin_mapping(name);
    const std::vector<double> serial = f->evaluate(mesh).values;
    for (int threads : {1, 4}) {
      // Four evaluations at once, half through one shared context (concurrent first calls wait for
      // one eigensolve) and half on their own.
      const LazyMeshContext context(mesh);
      std::vector<std::vector<double>> got(4);
      tbb::task_arena arena(threads);
      arena.execute([&] {
        tbb::parallel_for(0, 4, [&](int i) {
          got[static_cast<std::size_t>(i)] = (i % 2 ? f->evaluate_in(mesh, context) : f->evaluate(mesh)).values;
        });
      });
      INFO(name << ", " << threads << " threads");
      for (const auto& values : got) CHECK(values == serial);
    }
  }
}

TEST_CASE("an eigensolver failure is a PluginError naming the mesh size and what to try, never a crash",
          "[mapping][spectral][errors]") {
  SECTION("more eigenpairs than the mesh has vertices") {
    const TriangleMesh small = sfx::testing::renormalize(sfx::testing::icosphere(0));  // 12 vertices
    for (const char* name : kSpectral) {
      INFO(name);
      const auto f = make_builtin_mapping(name);
      CHECK_THROWS_MATCHES(f->evaluate(small), PluginError,
                           Catch::Matchers::Predicate<PluginError>([](const PluginError& e) {
                             const std::string what = e.what();
                             return what.find("12 vertices") != std::string::npos &&
                                    what.find("lower `eigenpairs`") != std::string::npos;
                           }));
      const LazyMeshContext context(small);
      CHECK_THROWS_AS(f->evaluate_in(small, context), PluginError);
    }
  }
  SECTION("a Lanczos iteration that cannot converge") {
    const TriangleMesh sphere = sfx::testing::icosphere(3);
    LaplaceSpectrumOptions hopeless;
    hopeless.max_iterations = 1;
    hopeless.tolerance = 1e-300;
    CHECK_THROWS_WITH(laplace_spectrum(sphere, 40, hopeless), Catch::Contains("did not converge") &&
                                                                  Catch::Contains("642 vertices") &&
                                                                  Catch::Contains("try fewer `eigenpairs`"));
  }
  SECTION("non-finite coordinates") {
    TriangleMesh broken = sfx::testing::icosphere(2);
    broken.vertices[7].y = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(make_builtin_mapping("auto-diffusion")->evaluate(broken), Catch::Contains("vertex 7"));
  }
  SECTION("laplace-eigenfunction: an eigenspace reaching the last eigenpair, and k beyond the count") {
    const TriangleMesh sphere = sfx::testing::renormalize(sfx::testing::icosphere(3));
    // The sphere's l = 2 eigenspace is lambda_4..lambda_8; with 9 eigenpairs nothing shows it ends.
    Params p = with_int("eigenpairs", 9, with_int("k", 4));
    CHECK_THROWS_WITH(make_builtin_mapping("laplace-eigenfunction", p)->evaluate(sphere),
                      Catch::Contains("raise `eigenpairs`"));
    p.set("eigenpairs", std::int64_t{10});
    CHECK_NOTHROW(make_builtin_mapping("laplace-eigenfunction", p)->evaluate(sphere));
    CHECK_THROWS_AS(make_builtin_mapping("laplace-eigenfunction", with_int("eigenpairs", 5, with_int("k", 4))),
                    ConfigError);
  }
}
