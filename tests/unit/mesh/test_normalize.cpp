// Normalization into the unit sphere: invariance, the recorded transform, composition.
#include <catch2/catch.hpp>

#include <cmath>

#include <sfx/error.hpp>
#include <sfx/geometry/bounding.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "mesh_test_support.hpp"

using sfx::Vec3;

namespace {

sfx::TriangleMesh transformed(const sfx::TriangleMesh& m, double scale, const Vec3& shift) {
  sfx::TriangleMesh out = m;
  for (auto& p : out.vertices) p = p * scale + shift;
  return out;
}

}  // namespace

TEST_CASE("normalize puts the minimal enclosing sphere at the unit sphere", "[normalize]") {
  sfx::TriangleMesh m = transformed(sfx_test::cube(), 3.0, {10, -20, 5});
  const sfx::Normalization n = sfx::normalize(m);
  // Cube of side 3 centred at (11.5, -18.5, 6.5): circumradius 3 * sqrt(3) / 2.
  CHECK(sfx::distance(n.center, {11.5, -18.5, 6.5}) < 1e-12);
  CHECK(n.scale == Approx(2.0 / (3.0 * std::sqrt(3.0))).epsilon(1e-12));
  CHECK(sfx_test::max_norm(m) == Approx(1.0).epsilon(1e-15));
  const sfx::Sphere s = sfx::minimal_enclosing_sphere(m.vertices);
  CHECK(sfx::norm(s.center) < 1e-12);
  CHECK(s.radius == Approx(1.0).epsilon(1e-12));
  for (const auto& p : m.vertices) CHECK(sfx::norm(p) == Approx(1.0).epsilon(1e-12));  // all corners on the sphere
}

TEST_CASE("the recorded normalization maps original to normalized coordinates", "[normalize]") {
  const sfx::TriangleMesh original = transformed(sfx_test::tetrahedron(), 7.0, {1, 2, 3});
  sfx::TriangleMesh m = original;
  sfx::normalize(m);
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    CHECK(sfx::distance((original.vertices[i] - m.normalization.center) * m.normalization.scale, m.vertices[i]) <
          1e-12);

  SECTION("a second normalization composes: the record still maps the original coordinates") {
    // A mesh already carrying a transform {c0, s0}, as if from an earlier step.
    sfx::TriangleMesh q = original;
    const Vec3 c0{-4, 0.5, 2};
    const double s0 = 0.3;
    for (auto& p : q.vertices) p = (p - c0) * s0;
    q.normalization = {c0, s0};
    const sfx::Normalization total = sfx::normalize(q);
    CHECK(total.scale == Approx(m.normalization.scale).epsilon(1e-12));
    CHECK(sfx::distance(total.center, m.normalization.center) < 1e-12);
    for (std::size_t i = 0; i < q.vertices.size(); ++i) {
      CHECK(sfx::distance((original.vertices[i] - total.center) * total.scale, q.vertices[i]) < 1e-12);
      CHECK(sfx::distance(q.vertices[i], m.vertices[i]) < 1e-12);
    }
  }
}

TEST_CASE("a scaled and translated copy normalizes to the same vertices", "[normalize]") {
  const std::vector<std::pair<double, Vec3>> cases = {
      {1e-3, {0, 0, 0}}, {250.0, {-1e3, 7, 42}}, {0.5, {1e4, 1e4, -1e4}}};
  sfx::TriangleMesh reference = sfx_test::cube();
  reference.vertices[7] = {1.4, 1.2, 1.1};  // break the symmetry a little
  sfx::TriangleMesh base = reference;
  sfx::normalize(base);
  for (const auto& [scale, shift] : cases) {
    INFO("scale " << scale);
    sfx::TriangleMesh copy = transformed(reference, scale, shift);
    sfx::normalize(copy);
    for (std::size_t i = 0; i < base.vertices.size(); ++i)
      CHECK(sfx::distance(copy.vertices[i], base.vertices[i]) < 1e-9);
  }
}

TEST_CASE("load_mesh normalizes unless told not to", "[normalize]") {
  sfx_test::TempDir dir;
  const std::string path = dir.write("big.off", sfx_test::to_off(transformed(sfx_test::cube(), 100.0, {5, 5, 5})));
  const sfx::TriangleMesh m = sfx::load_mesh(path);
  CHECK(sfx_test::max_norm(m) == Approx(1.0).epsilon(1e-15));
  CHECK(m.normalization.scale == Approx(1.0 / (50.0 * std::sqrt(3.0))));
  sfx::MeshLoadOptions raw;
  raw.normalize = false;
  const sfx::TriangleMesh r = sfx::load_mesh(path, raw);
  CHECK(r.normalization.scale == 1.0);
  CHECK(sfx_test::max_norm(r) == Approx(std::sqrt(3.0) * 105.0));
}

TEST_CASE("normalize refuses meshes it cannot scale", "[normalize]") {
  sfx::TriangleMesh empty;
  empty.source = "e.off";
  CHECK_THROWS_WITH(sfx::normalize(empty), Catch::Contains("e.off: cannot normalize a mesh without vertices"));
  sfx::TriangleMesh point = sfx_test::tetrahedron();
  for (auto& p : point.vertices) p = {1, 1, 1};
  CHECK_THROWS_WITH(sfx::normalize(point), Catch::Contains("all vertices coincide"));
  sfx::TriangleMesh bad = sfx_test::tetrahedron();
  bad.vertices[2].y = std::nan("");
  CHECK_THROWS_WITH(sfx::normalize(bad), Catch::Contains("vertex 2 has a non-finite coordinate"));
}
