// One mesh per class of the SHREC'07 watertight set (20 meshes): counts against stats.csv, and
// the genus from the Euler characteristic of the loaded mesh.
#include <catch2/catch.hpp>

#include <sfx/geometry/mesh_geometry.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "mesh_test_support.hpp"

TEST_CASE("a sample of the real meshes loads with the expected counts and genus", "[dataset-sample]") {
  const auto stats = sfx_test::dataset_stats();
  REQUIRE(stats.size() == 400);
  for (std::size_t i = 0; i < stats.size(); i += 20) {
    const auto& e = stats[i + (i / 20) % 20];  // a different position inside each class
    INFO(e.file << " (" << e.cls << ")");
    const sfx::PolygonSoup soup = sfx::read_polygon_soup(sfx_test::dataset_path(e));
    CHECK(soup.vertices.size() == e.vertices);
    CHECK(soup.faces.size() == e.faces);
    const sfx::TriangleMesh m = sfx::load_mesh(sfx_test::dataset_path(e));
    REQUIRE(m.vertex_count() == e.vertices);
    REQUIRE(m.face_count() == e.faces);
    const auto adjacency = sfx::vertex_adjacency(m);
    CHECK(adjacency.neighbors.size() == 2 * e.edges);
    // Closed orientable surface: V - E + F = 2 - 2g.
    const long chi = long(m.vertex_count()) - long(adjacency.neighbors.size() / 2) + long(m.face_count());
    CHECK((2 - chi) / 2 == e.genus);
    CHECK(sfx_test::max_norm(m) == Approx(1.0).epsilon(1e-9));
    CHECK(sfx::surface_area(m) > 0);
  }
}
