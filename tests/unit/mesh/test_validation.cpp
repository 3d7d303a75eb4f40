// Every kind of invalid mesh, hand-made, with the exact problem reported (kind, count, first
// offending elements) and load_mesh refusing it with all problems listed.
#include <catch2/catch.hpp>

#include <cmath>

#include <sfx/error.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "mesh_test_support.hpp"

using Catch::Contains;
using sfx_test::TempDir;

namespace {

sfx::PolygonSoup soup_of(const sfx::TriangleMesh& m) {
  sfx::PolygonSoup s;
  s.vertices = m.vertices;
  for (const auto& t : m.triangles) s.faces.push_back({t[0], t[1], t[2]});
  s.source = "hand.off";
  return s;
}

// By value: callers pass temporaries.
sfx::MeshProblem only_problem(const sfx::MeshValidation& v) {
  INFO(v.message("hand.off"));
  REQUIRE(v.problems.size() == 1);
  return v.problems.front();
}

// Two copies of the corner tetrahedron; the second shifted and glued as requested.
sfx::PolygonSoup two_tetrahedra(const sfx::Vec3& shift, std::size_t shared) {
  sfx::TriangleMesh t = sfx_test::tetrahedron();
  sfx::PolygonSoup s = soup_of(t);
  // The second copy reuses the first `shared` vertices (0, then 1) of the first copy.
  std::vector<sfx::VertexId> map(4);
  for (sfx::VertexId v = 0; v < 4; ++v) {
    if (v < shared) {
      map[v] = v;
    } else {
      map[v] = static_cast<sfx::VertexId>(s.vertices.size());
      s.vertices.push_back(t.vertices[v] * -1.0 + shift);
    }
  }
  // Mirroring flips orientation, so the second copy's faces are reversed to stay outward.
  for (const auto& f : t.triangles) s.faces.push_back({map[f[0]], map[f[2]], map[f[1]]});
  return s;
}

}  // namespace

TEST_CASE("valid closed meshes pass", "[validation]") {
  CHECK(sfx::validate_mesh(soup_of(sfx_test::tetrahedron())).ok());
  CHECK(sfx::validate_mesh(soup_of(sfx_test::cube())).ok());
  CHECK(sfx::validate_mesh(sfx_test::cube()).ok());
  CHECK(sfx::validate_mesh(sfx::PolygonSoup{}).message("x.off") ==
        "x.off: the mesh is empty (0 vertices, 0 faces); "
        "the file holds no surface");
}

TEST_CASE("boundary edges: an open cube", "[validation]") {
  sfx::PolygonSoup s = soup_of(sfx_test::cube());
  s.faces.erase(s.faces.begin());  // triangle 0-2-1
  const auto v = sfx::validate_mesh(s);
  const auto& p = only_problem(v);
  CHECK(p.kind == "boundary-edges");
  CHECK(p.count == 3);
  CHECK(v.message("cube.off") ==
        "cube.off: not a closed 2-manifold: 3 boundary edges (first: vertices 0-1, "
        "vertices 0-2, vertices 1-2); fill the holes so that every edge has exactly two faces");
}

TEST_CASE("non-manifold edges: two tetrahedra sharing an edge", "[validation]") {
  const auto v = sfx::validate_mesh(two_tetrahedra({0.5, 0.5, 0.5}, 2));
  const auto& p = only_problem(v);
  CHECK(p.kind == "non-manifold-edges");
  CHECK(p.count == 1);
  CHECK_THAT(p.detail,
             Contains("1 edge is shared by more than two faces (first: vertices 0-1 in 4 faces: 0, 1, 4, 5)"));
}

TEST_CASE("non-manifold vertices: two tetrahedra touching at a vertex", "[validation]") {
  const auto v = sfx::validate_mesh(two_tetrahedra({0, 0, 0}, 1));
  const auto& p = only_problem(v);  // one component (they share vertex 0), every edge has two faces
  CHECK(p.kind == "non-manifold-vertices");
  CHECK(p.count == 1);
  CHECK_THAT(p.detail, Contains("1 vertex joins separate sheets of faces (first: vertex 0 with 2 separate fans)"));
}

TEST_CASE("inconsistent orientation: one face flipped", "[validation]") {
  sfx::PolygonSoup s = soup_of(sfx_test::tetrahedron());
  std::swap(s.faces[3][1], s.faces[3][2]);
  const auto& p = only_problem(sfx::validate_mesh(s));
  CHECK(p.kind == "inconsistent-orientation");
  CHECK(p.count == 3);  // all three edges of the flipped face
  CHECK_THAT(p.detail, Contains("3 edges are traversed in the same direction by both of its faces (first: vertices "
                                "1-2 in faces 0 and 3"));
}

TEST_CASE("several connected components", "[validation]") {
  sfx::PolygonSoup s = two_tetrahedra({5, 5, 5}, 0);
  // A third, smaller part: one more tetrahedron far away.
  const sfx::VertexId base = static_cast<sfx::VertexId>(s.vertices.size());
  for (const auto& p : sfx_test::tetrahedron().vertices) s.vertices.push_back(p + sfx::Vec3{-9, 0, 0});
  for (const auto& t : sfx_test::tetrahedron().triangles) s.faces.push_back({base + t[0], base + t[1], base + t[2]});
  s.faces.pop_back();  // ... with a hole, which is reported too
  const auto v = sfx::validate_mesh(s);
  REQUIRE(v.problems.size() == 2);
  CHECK(v.has("boundary-edges"));
  REQUIRE(v.has("components"));
  const auto& p = v.problems.back().kind == "components" ? v.problems.back() : v.problems.front();
  CHECK(p.count == 3);
  CHECK_THAT(p.detail, Contains("3 connected components (faces per component: 4, 4, 3)"));
}

TEST_CASE("zero-area faces", "[validation]") {
  SECTION("a vertex on the opposite edge makes one face collinear") {
    sfx::PolygonSoup s = soup_of(sfx_test::tetrahedron());
    s.vertices[3] = {0.5, 0.5, 0};  // face 3 = (1, 2, 3) is now a segment
    const auto& p = only_problem(sfx::validate_mesh(s));
    CHECK(p.kind == "zero-area-faces");
    CHECK(p.count == 1);
    CHECK_THAT(p.detail, Contains("1 face has zero area (first: face 3); load_mesh repairs caps"));
    // A flat tetrahedron cannot be repaired: the flip would create an edge that exists already.
    CHECK_THROWS_WITH(sfx::build_mesh(s), Contains("hand.off (after flipping zero-area caps): 1 face has zero area"));
  }
  SECTION("coincident vertices") {
    sfx::PolygonSoup s = soup_of(sfx_test::tetrahedron());
    s.vertices[3] = s.vertices[1];  // faces 1 and 3 lose their area
    const auto& p = only_problem(sfx::validate_mesh(s));
    CHECK(p.count == 2);
    CHECK_THAT(p.detail, Contains("2 faces have zero area (first: face 1, face 3)"));
    sfx::MeshLoadOptions no_repair;
    no_repair.repair_zero_area = false;
    CHECK_THAT(sfx::validate_mesh(s, no_repair).message("x"), Contains("set MeshLoadOptions::repair_zero_area"));
  }
}

TEST_CASE("a zero-area cap is flipped away without changing the surface", "[validation]") {
  // The cube's top triangle 4-5-6 split at m = 8, the midpoint of the cube edge 4-5, and the
  // T-junction closed by the cap 4-5-8 (zero area): a closed, oriented 2-manifold.
  sfx::TriangleMesh c = sfx_test::cube();
  sfx::PolygonSoup s = soup_of(c);
  s.vertices.push_back({0.5, 0, 1});
  s.faces.erase(s.faces.begin() + 2);  // {4, 5, 6}
  s.faces.push_back({4, 8, 6});
  s.faces.push_back({8, 5, 6});
  s.faces.push_back({4, 5, 8});
  const auto& p = only_problem(sfx::validate_mesh(s));
  CHECK(p.kind == "zero-area-faces");
  CHECK_THAT(p.detail, Contains("face 13"));

  sfx::MeshLoadOptions o;
  o.normalize = false;
  const sfx::TriangleMesh m = sfx::build_mesh(s, o);
  CHECK(m.vertex_count() == 9);
  CHECK(m.face_count() == 14);
  CHECK(sfx::validate_mesh(m).ok());
  double area = 0;
  for (const auto& t : m.triangles) area += sfx::triangle_area(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
  CHECK(area == Approx(6.0));

  o.repair_zero_area = false;
  CHECK_THROWS_WITH(sfx::build_mesh(s, o), Contains("hand.off: 1 face has zero area (first: face 13); remove them, "
                                                    "or set MeshLoadOptions::repair_zero_area"));
  sfx::TriangleMesh direct = sfx::triangulate(s);
  CHECK(sfx::flip_zero_area_caps(direct) == 1);
  CHECK(sfx::flip_zero_area_caps(direct) == 0);
}

TEST_CASE("degenerate faces: repeated index and too few vertices", "[validation]") {
  TempDir dir;
  const std::string path = dir.write("rep.off",
                                     "OFF\n4 6 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                     "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 1 1 2\n2 0 1\n");
  const auto v = sfx::validate_mesh(sfx::read_polygon_soup(path));
  const auto& p = only_problem(v);
  CHECK(p.kind == "degenerate-faces");
  CHECK(p.count == 2);
  CHECK_THAT(p.detail, Contains("2 degenerate faces (first: face 4 (line 11) repeats vertex 1, face 5 (line 12) has "
                                "only 2 vertices); remove them"));
}

TEST_CASE("non-finite coordinates are reported with the vertex and its line", "[validation]") {
  TempDir dir;
  const std::string path = dir.write("nan.off",
                                     "OFF\n4 4 0\n0 0 0\nnan 0 0\n0 1 0\n0 0 inf\n"
                                     "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const auto v = sfx::validate_mesh(sfx::read_polygon_soup(path));
  const auto& p = only_problem(v);
  CHECK(p.kind == "non-finite-coordinates");
  CHECK(p.count == 2);
  CHECK_THAT(p.detail, Contains("2 vertices have non-finite coordinates (first: vertex 1 (line 4) = (nan, 0, 0), "
                                "vertex 3 (line 6) = (0, 0, inf))"));
}

TEST_CASE("out-of-range indices name the face, the index and the valid range", "[validation]") {
  TempDir dir;
  const std::string path = dir.write("range.off",
                                     "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                     "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 9\n");
  const auto v = sfx::validate_mesh(sfx::read_polygon_soup(path));
  REQUIRE(v.has("out-of-range-indices"));
  CHECK(v.problems.front().kind == "out-of-range-indices");
  CHECK_THAT(v.problems.front().detail,
             Contains("1 face refers to vertices that do not exist (first: face 3 (line 10) uses vertex 9; the mesh "
                      "has 4 vertices, indices 0-3, counted from 0: in an OBJ file, which counts from 1, add 1)"));
  // Without that face the rest is open: that is reported as well.
  CHECK(v.has("boundary-edges"));
  CHECK_THROWS_WITH(sfx::load_mesh(path), Contains("range.off: 2 problems:\n  1. 1 face refers") &&
                                              Contains("\n  2. not a closed 2-manifold: 3 boundary edges"));
}

TEST_CASE("unreferenced vertices", "[validation]") {
  sfx::PolygonSoup s = soup_of(sfx_test::tetrahedron());
  s.vertices.push_back({3, 3, 3});
  s.vertices.push_back({4, 3, 3});
  const auto& p = only_problem(sfx::validate_mesh(s));
  CHECK(p.kind == "unreferenced-vertices");
  CHECK(p.count == 2);
  CHECK_THAT(p.detail, Contains("2 vertices are not used by any face (first: vertex 4, vertex 5)"));
}

TEST_CASE("load_mesh lists every problem of a badly broken file", "[validation]") {
  TempDir dir;
  // Open (one face missing), a repeated index, a stray vertex and a NaN (also unused): four problems.
  const std::string path = dir.write("broken.obj",
                                     "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 7 7 7\nv nan 0 0\n"
                                     "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 1 1 4\n");
  try {
    sfx::load_mesh(path);
    FAIL("broken.obj was accepted");
  } catch (const sfx::MeshError& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Contains("broken.obj: 4 problems:"));
    CHECK_THAT(m, Contains("1 vertex has non-finite coordinates (first: vertex 5 (line 6) = (nan, 0, 0))"));
    CHECK_THAT(m, Contains("1 degenerate face (first: face 3 (line 10) repeats vertex 0)"));
    CHECK_THAT(m, Contains("3 boundary edges (first: vertices 1-2, vertices 1-3, vertices 2-3)"));
    CHECK_THAT(m, Contains("2 vertices are not used by any face (first: vertex 4 (line 5), vertex 5 (line 6))"));
  }
}

TEST_CASE("STL: corners collapsing onto one vertex are reported, not dropped", "[validation]") {
  sfx::TriangleMesh t = sfx_test::tetrahedron();
  t.vertices.push_back(t.vertices[0]);  // a face whose corners weld to 0, 1, 0
  t.triangles.push_back({0, 1, 4});
  TempDir dir;
  const auto soup = sfx::read_polygon_soup(dir.write("weld.stl", sfx_test::to_binary_stl(t)));
  CHECK(soup.vertices.size() == 4);
  REQUIRE(soup.faces.size() == 5);
  const auto v = sfx::validate_mesh(soup);
  CHECK(v.has("degenerate-faces"));
  CHECK_THAT(v.message("weld.stl"), Contains("face 4 repeats vertex 0"));
}
