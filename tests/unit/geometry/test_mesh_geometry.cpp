// Surface area, barycenter, vertex areas and adjacency on hand-computed meshes.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

#include <sfx/error.hpp>
#include <sfx/geometry/mesh_geometry.hpp>

using sfx::Vec3;

namespace {

// Right-angled corner tetrahedron, outward orientation.
sfx::TriangleMesh corner_tetrahedron() {
  sfx::TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

sfx::TriangleMesh unit_cube(const Vec3& shift = {0, 0, 0}) {
  sfx::TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back(Vec3{double(i & 1), double((i >> 1) & 1), double(i >> 2)} + shift);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

}  // namespace

TEST_CASE("surface area of hand-computed meshes", "[mesh_geometry]") {
  const double s = std::sqrt(3.0) / 2.0;  // the slanted face of the corner tetrahedron
  CHECK(sfx::surface_area(corner_tetrahedron()) == Approx(1.5 + s));
  CHECK(sfx::surface_area(unit_cube()) == Approx(6.0));
  CHECK(sfx::surface_area(sfx::TriangleMesh{}) == 0.0);
}

TEST_CASE("surface barycenter is area weighted and follows translations", "[mesh_geometry]") {
  const double s = std::sqrt(3.0) / 2.0;
  // Face centroids (1/3,1/3,0), (1/3,0,1/3), (0,1/3,1/3) with area 1/2, and (1/3,1/3,1/3) with area s.
  const double expected = (1.0 / 3.0) * (1.0 + s) / (1.5 + s);
  const Vec3 b = sfx::surface_barycenter(corner_tetrahedron());
  CHECK(b.x == Approx(expected));
  CHECK(b.y == Approx(expected));
  CHECK(b.z == Approx(expected));
  // Not the vertex average (1/4 each): the weighting matters.
  CHECK(std::abs(b.x - 0.25) > 0.01);

  const Vec3 shift{5, -3, 2};
  CHECK(sfx::distance(sfx::surface_barycenter(unit_cube(shift)), Vec3{0.5, 0.5, 0.5} + shift) < 1e-12);

  sfx::TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  CHECK_THROWS_AS(sfx::surface_barycenter(flat), sfx::MeshError);
}

TEST_CASE("vertex areas are a third of the incident triangle areas", "[mesh_geometry]") {
  const double s = std::sqrt(3.0) / 2.0;
  const auto a = sfx::vertex_areas(corner_tetrahedron());
  REQUIRE(a.size() == 4);
  CHECK(a[0] == Approx(0.5));              // three right triangles of area 1/2
  CHECK(a[1] == Approx((1.0 + s) / 3.0));  // two right triangles and the slanted one
  CHECK(a[2] == Approx((1.0 + s) / 3.0));
  CHECK(a[3] == Approx((1.0 + s) / 3.0));
  const auto c = sfx::vertex_areas(unit_cube());
  CHECK(std::accumulate(c.begin(), c.end(), 0.0) == Approx(6.0));

  sfx::TriangleMesh isolated = corner_tetrahedron();
  isolated.vertices.push_back({9, 9, 9});
  CHECK(sfx::vertex_areas(isolated).back() == 0.0);
}

TEST_CASE("vertex adjacency is CSR, sorted, with edge lengths", "[mesh_geometry]") {
  const auto adj = sfx::vertex_adjacency(corner_tetrahedron());
  REQUIRE(adj.offsets.size() == 5);
  CHECK(adj.offsets.front() == 0);
  CHECK(adj.offsets.back() == 12);  // 6 edges, both directions
  const std::vector<sfx::VertexId> expected{1, 2, 3, 0, 2, 3, 0, 1, 3, 0, 1, 2};
  CHECK(adj.neighbors == expected);
  CHECK(adj.lengths[0] == Approx(1.0));             // 0-1
  CHECK(adj.lengths[4] == Approx(std::sqrt(2.0)));  // 1-2

  const auto cube = sfx::vertex_adjacency(unit_cube());
  CHECK(cube.neighbors.size() == 36);  // E = 3F/2 = 18 edges
  for (std::size_t v = 0; v < 8; ++v)
    for (std::size_t k = cube.offsets[v]; k + 1 < cube.offsets[v + 1]; ++k)
      CHECK(cube.neighbors[k] < cube.neighbors[k + 1]);
  for (double l : cube.lengths) CHECK((l == Approx(1.0) || l == Approx(std::sqrt(2.0))));
}

TEST_CASE("mesh geometry refuses out-of-range vertex indices", "[mesh_geometry]") {
  sfx::TriangleMesh m = corner_tetrahedron();
  m.source = "broken.off";
  m.triangles.push_back({0, 1, 7});
  CHECK_THROWS_WITH(sfx::surface_area(m),
                    Catch::Contains("broken.off") && Catch::Contains("face 4") && Catch::Contains("vertex 7"));
  CHECK_THROWS_AS(sfx::vertex_adjacency(m), sfx::MeshError);
}
