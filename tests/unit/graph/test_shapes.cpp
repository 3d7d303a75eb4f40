// The analytic shapes every other test builds on: closed, oriented, manifold, right genus, and
// close to the analytic surface they sample.
#include <catch2/catch.hpp>

#include <cmath>

#include <sfx/error.hpp>

#include "support/shapes.hpp"

using namespace sfx;
using namespace sfx::testing;

namespace {
constexpr double kPi = 3.14159265358979323846;

void check_closed_surface(const TriangleMesh& mesh, int genus) {
  INFO(mesh.source << ": " << mesh.vertex_count() << " vertices, " << mesh.face_count() << " faces");
  CHECK(manifold_problem(mesh).empty());
  CHECK(manifold_problem(mesh) == "");
  CHECK(connected_component_count(mesh) == 1);
  CHECK(euler_characteristic(mesh) == 2 - 2 * genus);
  CHECK(mesh_genus(mesh) == genus);
  CHECK(signed_volume(mesh) > 0);  // outward orientation
}
}  // namespace

TEST_CASE("icosphere is a closed genus-0 surface close to the sphere", "[shapes]") {
  for (int s : {0, 1, 3, 5}) {
    const auto mesh = icosphere(s, 2.0);
    CHECK(mesh.face_count() == 20u * (1u << (2 * s)));
    check_closed_surface(mesh, 0);
    for (const auto& p : mesh.vertices) CHECK(norm(p) == Approx(2.0).epsilon(1e-12));
  }
  const auto fine = icosphere(5, 2.0);
  CHECK(mesh_area(fine) == Approx(4 * kPi * 4).epsilon(2e-3));
  CHECK(signed_volume(fine) == Approx(4.0 / 3.0 * kPi * 8).epsilon(3e-3));
}

TEST_CASE("uv sphere and capsule are closed genus-0 surfaces of the right size", "[shapes]") {
  const auto sphere = uv_sphere(64, 32, 1.5);
  check_closed_surface(sphere, 0);
  CHECK(mesh_area(sphere) == Approx(4 * kPi * 1.5 * 1.5).epsilon(3e-3));

  const double r = 0.3, length = 1.2;
  const auto cap = capsule(r, length, 96, 24, 8);
  check_closed_surface(cap, 0);
  CHECK(mesh_area(cap) == Approx(4 * kPi * r * r + 2 * kPi * r * length).epsilon(2e-3));
  CHECK(signed_volume(cap) == Approx(4.0 / 3.0 * kPi * r * r * r + kPi * r * r * length).epsilon(3e-3));
  double zmin = 1e9, zmax = -1e9;
  for (const auto& p : cap.vertices) zmin = std::min(zmin, p.z), zmax = std::max(zmax, p.z);
  CHECK(zmin == Approx(-length / 2 - r));
  CHECK(zmax == Approx(length / 2 + r));
  check_closed_surface(capsule(0.5, 0.0, 12, 3, 1), 0);  // degenerate body: a sphere
}

TEST_CASE("parametric torus has genus one and the analytic area", "[shapes]") {
  const auto t = torus(1.0, 0.4, 128, 64);
  check_closed_surface(t, 1);
  CHECK(mesh_area(t) == Approx(4 * kPi * kPi * 1.0 * 0.4).epsilon(2e-3));
  CHECK(signed_volume(t) == Approx(2 * kPi * kPi * 1.0 * 0.16).epsilon(3e-3));
}

TEST_CASE("marching tetrahedra gives closed manifolds: ball, torus, chains of tori", "[shapes]") {
  const auto ball = marching_tetrahedra([](const Vec3& p) { return norm(p) - 0.7; }, {-1, -1, -1}, {1, 1, 1}, 0.05);
  check_closed_surface(ball, 0);
  CHECK(signed_volume(ball) == Approx(4.0 / 3.0 * kPi * 0.343).epsilon(0.03));
  for (const auto& p : ball.vertices) CHECK(std::abs(norm(p) - 0.7) < 0.05);

  for (int g = 1; g <= 3; ++g) check_closed_surface(genus_surface(g), g);
  check_closed_surface(genus_surface(2, 0.05), 2);
  // The box must contain the surface.
  auto too_big = [] {
    return marching_tetrahedra([](const Vec3& p) { return norm(p) - 2; }, {-1, -1, -1}, {1, 1, 1}, 0.1);
  };
  CHECK_THROWS_AS(too_big(), sfx::Error);
}

TEST_CASE("two disjoint balls give two components", "[shapes]") {
  auto phi = [](const Vec3& p) { return std::min(distance(p, {-0.6, 0, 0}) - 0.4, distance(p, {0.6, 0, 0}) - 0.4); };
  const auto mesh = marching_tetrahedra(phi, {-1.2, -0.6, -0.6}, {1.2, 0.6, 0.6}, 0.05);
  CHECK(manifold_problem(mesh).empty());
  CHECK(connected_component_count(mesh) == 2);
  CHECK(euler_characteristic(mesh) == 4);
}

TEST_CASE("star shapes are genus 0 with arms reaching the requested length", "[shapes]") {
  for (int k = 3; k <= 5; ++k) {
    const auto s = star(k);
    check_closed_surface(s, 0);
    double reach = 0;
    for (const auto& p : s.vertices) reach = std::max(reach, norm(p));
    CHECK(reach == Approx(1.5 + 0.2).margin(0.04));
  }
}

TEST_CASE("manifold_problem names what is wrong", "[shapes]") {
  auto mesh = icosphere(1);
  CHECK(manifold_problem(mesh).empty());
  auto flipped = mesh;
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
  CHECK(manifold_problem(flipped).find("edge") != std::string::npos);
  auto open = mesh;
  open.triangles.pop_back();
  CHECK(manifold_problem(open).find("no opposite") != std::string::npos);
  auto unused = mesh;
  unused.vertices.push_back({5, 5, 5});
  CHECK(manifold_problem(unused).find("not used") != std::string::npos);
  // Two spheres sharing one vertex: edges are fine, the vertex is not.
  // The second sphere is the first reflected through its vertex 0, and reuses that vertex.
  const auto a = icosphere(1);
  TriangleMesh pinched = a;
  const auto offset = VertexId(a.vertices.size() - 1);
  const Vec3 shift = a.vertices[0] * 2.0;
  for (VertexId v = 1; v < a.vertices.size(); ++v) pinched.vertices.push_back(shift - a.vertices[v]);
  for (auto t : a.triangles) {
    for (auto& v : t) v = v == 0 ? 0 : v + offset;
    pinched.triangles.push_back(t);
  }
  CHECK(manifold_problem(pinched).find("manifold vertex") != std::string::npos);
}

TEST_CASE("random similarity preserves distance ratios and normalize_copy fits the unit sphere", "[shapes]") {
  const auto mesh = capsule(0.3, 1.0, 16, 4, 4);
  for (std::uint64_t seed : {1u, 2u, 3u, 42u}) {
    const auto sim = random_similarity(seed);
    // Rotation is orthonormal with det +1.
    const auto& R = sim.rotation;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double d = 0;
        for (int k = 0; k < 3; ++k) d += R[i][k] * R[j][k];
        CHECK(d == Approx(i == j ? 1.0 : 0.0).margin(1e-12));
      }
    const double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                       R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                       R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
    CHECK(det == Approx(1.0).margin(1e-12));
    CHECK(sim.scale >= 0.25);
    CHECK(sim.scale <= 4.0);
    const auto moved = transformed(mesh, sim);
    CHECK(distance(moved.vertices[0], moved.vertices[7]) ==
          Approx(sim.scale * distance(mesh.vertices[0], mesh.vertices[7])));
    CHECK(mesh_area(moved) == Approx(sim.scale * sim.scale * mesh_area(mesh)));
    CHECK(signed_volume(moved) > 0);  // a rotation, not a reflection

    const auto unit = normalize_copy(moved);
    double reach = 0;
    for (const auto& p : unit.vertices) reach = std::max(reach, norm(p));
    CHECK(reach == Approx(1.0));
    // The recorded normalization maps the original vertices to the normalized ones.
    const auto& n = unit.normalization;
    CHECK(distance((moved.vertices[5] - n.center) * n.scale, unit.vertices[5]) < 1e-12);
  }
  CHECK(random_similarity(7).translation == random_similarity(7).translation);
  CHECK(random_similarity(7).translation != random_similarity(8).translation);
}
