// All 400 meshes of the SHREC'07 watertight set (label "dataset"): each reads with the counts of
// stats.csv, validates, and normalizes into the unit sphere.
#include <catch2/catch.hpp>

#include <sfx/geometry/bounding.hpp>
#include <sfx/geometry/mesh_geometry.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "mesh_test_support.hpp"

TEST_CASE("every real mesh loads, validates and normalizes", "[dataset]") {
  const auto stats = sfx_test::dataset_stats();
  REQUIRE(stats.size() == 400);
  std::size_t loaded = 0, with_caps = 0;
  for (const auto& e : stats) {
    INFO(e.file << " (" << e.cls << ")");
    const sfx::PolygonSoup soup = sfx::read_polygon_soup(sfx_test::dataset_path(e));
    REQUIRE(soup.vertices.size() == e.vertices);
    REQUIRE(soup.faces.size() == e.faces);
    // The files are closed oriented 2-manifolds; a few hold zero-area caps (mesh 351), which
    // build_mesh flips away.
    const sfx::MeshValidation v = sfx::validate_mesh(soup);
    INFO(v.message(e.file));
    for (const auto& p : v.problems) CHECK(p.kind == "zero-area-faces");
    if (!v.ok()) ++with_caps;
    const sfx::TriangleMesh m = sfx::build_mesh(soup);
    REQUIRE(m.face_count() == e.faces);
    CHECK(sfx::validate_mesh(m).ok());
    CHECK(sfx_test::max_norm(m) == Approx(1.0).margin(1e-9));
    const sfx::Sphere s = sfx::minimal_enclosing_sphere(m.vertices);
    CHECK(sfx::norm(s.center) < 1e-9);
    const auto adjacency = sfx::vertex_adjacency(m);
    CHECK(adjacency.neighbors.size() == 2 * e.edges);
    const long chi = long(m.vertex_count()) - long(e.edges) + long(m.face_count());
    CHECK((2 - chi) / 2 == e.genus);
    ++loaded;
  }
  CHECK(loaded == 400);
  CHECK(with_caps <= 5);  // so far only 351; a jump means the zero-area criterion changed
}
