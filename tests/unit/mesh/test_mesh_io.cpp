// Reading every format, gzip, writing and round trips, content hashes.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include <sfx/error.hpp>
#include <sfx/geometry/mesh_geometry.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "mesh_test_support.hpp"

using Catch::Contains;
using sfx_test::TempDir;

namespace {

sfx::MeshLoadOptions raw() {
  sfx::MeshLoadOptions o;
  o.normalize = false;
  return o;
}

// Same vertices (within tol) and the same triangles.
void require_same(const sfx::TriangleMesh& a, const sfx::TriangleMesh& b, double tol) {
  REQUIRE(a.vertices.size() == b.vertices.size());
  REQUIRE(a.triangles.size() == b.triangles.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) REQUIRE(sfx::distance(a.vertices[i], b.vertices[i]) <= tol);
  for (std::size_t i = 0; i < a.triangles.size(); ++i) REQUIRE(a.triangles[i] == b.triangles[i]);
}

// Same triangles, corner by corner, by position (readers may number vertices differently).
void require_same_geometry(const sfx::TriangleMesh& a, const sfx::TriangleMesh& b) {
  REQUIRE(a.vertices.size() == b.vertices.size());
  REQUIRE(a.triangles.size() == b.triangles.size());
  for (std::size_t i = 0; i < a.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) REQUIRE(a.vertices[a.triangles[i][k]] == b.vertices[b.triangles[i][k]]);
}

}  // namespace

TEST_CASE("OFF: a hand-written file is read exactly, with comments, colours and line numbers", "[mesh_io]") {
  TempDir dir;
  const std::string path = dir.write("tet.off",
                                     "OFF\n"
                                     "# a corner tetrahedron\n"
                                     "4 4 6\n"
                                     "0 0 0\n"
                                     "1 0 0   # comment after a vertex\n"
                                     "0 1 0\n"
                                     "\n"
                                     "0 0 0.1\n"
                                     "3 0 2 1\n"
                                     "3 0 1 3 255 0 0\n"  // face colour
                                     "3 0 3 2\n"
                                     "3 1 2 3\n");
  const sfx::PolygonSoup soup = sfx::read_polygon_soup(path);
  REQUIRE(soup.vertices.size() == 4);
  REQUIRE(soup.faces.size() == 4);
  CHECK(soup.vertices[3] == sfx::Vec3(0, 0, 0.1));
  CHECK(soup.faces[1] == std::vector<sfx::VertexId>{0, 1, 3});
  CHECK(soup.vertex_lines == std::vector<std::size_t>{4, 5, 6, 8});
  CHECK(soup.face_lines.front() == 9);
  CHECK(soup.source == path);
  CHECK(sfx::validate_mesh(soup).ok());
}

TEST_CASE("every format reads the same cube", "[mesh_io]") {
  TempDir dir;
  const sfx::TriangleMesh cube = sfx_test::cube();
  const std::vector<std::pair<std::string, std::string>> files = {
      {"cube.off", sfx_test::to_off(cube)},
      {"cube.obj", sfx_test::to_obj(cube)},
      {"cube.ply", sfx_test::to_ascii_ply(cube)},
      {"cube_le.ply", sfx_test::to_binary_ply(cube, false)},
      {"cube_be.ply", sfx_test::to_binary_ply(cube, true)},
      {"cube.stl", sfx_test::to_ascii_stl(cube)},
      {"cube_binary.stl", sfx_test::to_binary_stl(cube)},
      {"CUBE.OFF", sfx_test::to_off(cube)},
  };
  for (const auto& [name, content] : files) {
    INFO(name);
    const sfx::TriangleMesh m = sfx::load_mesh(dir.write(name, content), raw());
    require_same_geometry(m, cube);
    CHECK(sfx::surface_area(m) == Approx(6.0));
  }
}

TEST_CASE("OBJ: relative indices, v/vt/vn references and ignored attributes", "[mesh_io]") {
  TempDir dir;
  const std::string path = dir.write("tet.obj",
                                     "mtllib tet.mtl\n"
                                     "o tet\n"
                                     "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 2 2\n"  // w = 2 -> z = 1
                                     "vt 0 0\nvn 0 0 1\n"
                                     "usemtl none\ns off\n"
                                     "f -4 -2 -3\n"
                                     "f 1/1 2/1 4/1\n"
                                     "f 1//1 4//1 3//1\n"
                                     "f 2/1/1 3/1/1 4/1/1\n");
  const sfx::TriangleMesh m = sfx::load_mesh(path, raw());
  require_same(m, sfx_test::tetrahedron(), 0.0);
}

TEST_CASE("polygons are triangulated by ear clipping, or refused when triangulation is off", "[mesh_io]") {
  TempDir dir;
  // An L-shaped prism: two non-convex hexagons and six quads. A fan from a reflex corner would
  // produce triangles outside the L and inflate the area.
  const std::string l_prism =
      "OFF\n12 8 0\n"
      "0 0 0\n2 0 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n"
      "0 0 1\n2 0 1\n2 1 1\n1 1 1\n1 2 1\n0 2 1\n"
      "6 3 2 1 0 5 4\n"    // bottom, seen from below (fan from 3 = the reflex corner)
      "6 9 10 11 6 7 8\n"  // top, starting at the reflex corner
      "4 0 1 7 6\n4 1 2 8 7\n4 2 3 9 8\n4 3 4 10 9\n4 4 5 11 10\n4 5 0 6 11\n";
  const std::string path = dir.write("l.off", l_prism);
  const sfx::TriangleMesh m = sfx::load_mesh(path, raw());
  CHECK(m.triangles.size() == 2 * 4 + 6 * 2);
  // Two L faces of area 3, sides: perimeter 8 times height 1.
  CHECK(sfx::surface_area(m) == Approx(2 * 3.0 + 8.0));
  CHECK(sfx::validate_mesh(m).ok());

  sfx::MeshLoadOptions no_triangulation = raw();
  no_triangulation.triangulate = false;
  CHECK_THROWS_WITH(sfx::load_mesh(path, no_triangulation),
                    Contains("8 faces are not triangles (first: face 0 (line 15) has 6 vertices") &&
                        Contains("refused because triangulation is off"));
}

TEST_CASE("a closed mesh with every face pointing inward is flipped outward", "[mesh_io]") {
  sfx::TriangleMesh inward = sfx_test::cube();
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  TempDir dir;
  const sfx::TriangleMesh m = sfx::load_mesh(dir.write("inward.off", sfx_test::to_off(inward)), raw());
  require_same(m, sfx_test::cube(), 0.0);
}

TEST_CASE("gzip-compressed files read like the plain ones", "[mesh_io]") {
  TempDir dir;
  const sfx::TriangleMesh cube = sfx_test::cube();
  const std::string plain = dir.write("cube.off", sfx_test::to_off(cube));
  const std::string packed = sfx_test::write_gz(dir, "cube.off.gz", sfx_test::to_off(cube));
  const std::string ply = sfx_test::write_gz(dir, "cube.ply.gz", sfx_test::to_binary_ply(cube, false));
  require_same(sfx::load_mesh(packed, raw()), cube, 0.0);
  require_same(sfx::load_mesh(ply, raw()), cube, 0.0);
  // Detected by magic bytes even without the .gz suffix.
  require_same(sfx::load_mesh(dir.write("sneaky.off", sfx_test::gzip(sfx_test::to_off(cube))), raw()), cube, 0.0);
  CHECK(sfx::file_content_hash(plain) == sfx::file_content_hash(packed));

  std::string truncated = sfx_test::gzip(sfx_test::to_off(cube));
  truncated.resize(truncated.size() / 2);
  CHECK_THROWS_WITH(sfx::load_mesh(dir.write("cut.off.gz", truncated)),
                    Contains("cut.off.gz") && Contains("corrupt or truncated gzip"));
  CHECK_THROWS_WITH(sfx::load_mesh(dir.write("junk.off.gz", sfx_test::gzip(sfx_test::to_off(cube)) + "junk")),
                    Contains("4 unexpected bytes after the compressed data"));
  // Concatenated gzip members are one stream (as gzip(1) reads them).
  const std::string off = sfx_test::to_off(cube);
  const std::string two = sfx_test::gzip(off.substr(0, 40)) + sfx_test::gzip(off.substr(40));
  require_same(sfx::load_mesh(dir.write("members.off.gz", two), raw()), cube, 0.0);
  std::string corrupt = sfx_test::gzip(sfx_test::to_off(cube));
  for (std::size_t i = 12; i < corrupt.size() - 8; ++i) corrupt[i] = static_cast<char>(corrupt[i] ^ 0x5a);
  CHECK_THROWS_WITH(sfx::load_mesh(dir.write("bad.off.gz", corrupt)), Contains("corrupt or truncated gzip"));
}

TEST_CASE("write then read gives the same mesh", "[mesh_io]") {
  TempDir dir;
  sfx::TriangleMesh m = sfx_test::cube();
  // Coordinates that need all 17 digits.
  for (auto& p : m.vertices) p = p * (1.0 / 3.0) + sfx::Vec3{0.1, -1e-7, 12345.678901234567};
  SECTION("OFF and OBJ are exact") {
    for (const char* name : {"out.off", "out.obj"}) {
      INFO(name);
      sfx::write_mesh(m, dir.file(name));
      require_same(sfx::load_mesh(dir.file(name), raw()), m, 0.0);
    }
  }
  SECTION("PLY is exact too (double coordinates)") {
    sfx::write_mesh(m, dir.file("out.ply"));
    require_same(sfx::load_mesh(dir.file("out.ply"), raw()), m, 0.0);
  }
  SECTION("coloured PLY") {
    std::vector<std::array<std::uint8_t, 3>> colors(m.triangles.size(), {255, 0, 0});
    colors[3] = {0, 128, 255};
    sfx::write_ply(m, colors, dir.file("colored.ply"));
    const std::string text = sfx_test::read_text(dir.file("colored.ply"));
    CHECK_THAT(text, Contains("property uchar red") && Contains("3 5 7 6 0 128 255\n"));
    const sfx::PolygonSoup soup = sfx::read_polygon_soup(dir.file("colored.ply"));
    CHECK(soup.faces.size() == m.triangles.size());
    colors.pop_back();
    CHECK_THROWS_WITH(sfx::write_ply(m, colors, dir.file("x.ply")), Contains("11 face colours given for 12 faces"));
  }
  SECTION("bad requests are refused") {
    CHECK_THROWS_WITH(sfx::write_mesh(m, dir.file("out.xyz")), Contains("use .off, .obj or .ply"));
    CHECK_THROWS_WITH(sfx::write_mesh(m, dir.file("missing/dir/out.off")), Contains("cannot open"));
    sfx::TriangleMesh broken = m;
    broken.triangles.push_back({0, 1, 99});
    CHECK_THROWS_WITH(sfx::write_mesh(broken, dir.file("b.off")), Contains("face 12"));
  }
}

TEST_CASE("content hash is XXH3-128 of the decompressed bytes", "[mesh_io]") {
  TempDir dir;
  // What xxh128sum prints: "" -> 99aa06d3014798d86001c324468d497f, "a" -> a96faf705af16834e6c632b61e964e1f.
  CHECK(sfx::file_content_hash(dir.write("empty.off", "")) == "99aa06d3014798d86001c324468d497f");
  CHECK(sfx::file_content_hash(dir.write("a.off", "a")) == "a96faf705af16834e6c632b61e964e1f");
  CHECK(sfx::file_content_hash(sfx_test::write_gz(dir, "a.off.gz", "a")) == "a96faf705af16834e6c632b61e964e1f");
  const std::string off = sfx_test::to_off(sfx_test::cube());
  std::string changed = off;
  changed[changed.size() - 2] = '4';
  CHECK(sfx::file_content_hash(dir.write("x.off", off)) != sfx::file_content_hash(dir.write("y.off", changed)));
  CHECK_THROWS_AS(sfx::file_content_hash(dir.file("nope.off")), sfx::MeshError);
}

TEST_CASE("max_faces refuses larger meshes", "[mesh_io]") {
  TempDir dir;
  const std::string path = dir.write("cube.off", sfx_test::to_off(sfx_test::cube()));
  sfx::MeshLoadOptions o;
  o.max_faces = 10;
  CHECK_THROWS_WITH(sfx::load_mesh(path, o), Contains("12 faces, more than a mesh within the limit of 10 triangles"));
  // build_mesh() counts triangles of polygons too: a quad is two.
  sfx::PolygonSoup quads = sfx::read_polygon_soup(path);
  quads.faces = {{0, 1, 2, 3}, {0, 1, 2, 3}, {0, 1, 2, 3}, {0, 1, 2, 3}, {0, 1, 2, 3}, {0, 1, 2, 3}};
  CHECK_THROWS_WITH(sfx::build_mesh(quads, o), Contains("12 triangles exceed the limit of 10"));
  o.max_faces = 12;
  CHECK(sfx::load_mesh(path, o).face_count() == 12);
}

TEST_CASE("max_faces is checked while reading, before a header count or a bomb allocates", "[mesh_io]") {
  // 10 triangles use at most 30 vertices: a file with more is refused by the reader itself.
  TempDir dir;
  sfx::MeshLoadOptions o;
  o.max_faces = 10;
  std::string points;
  for (int i = 0; i < 31; ++i) points += "0 0 0\n";
  auto error_of = [&](const std::string& path) -> std::string {
    try {
      sfx::read_polygon_soup(path, o);
    } catch (const sfx::MeshError& e) {
      return e.what();
    }
    return "no error";
  };
  CHECK_THAT(error_of(sfx_test::write_gz(dir, "v.off.gz", "OFF\n31 1 0\n" + points + "3 0 1 2\n")),
             Contains("v.off.gz:2: the header declares 31 vertices, more than the 30 that a mesh within the "
                      "limit of 10 triangles (dataset.max_faces in an experiment) can use"));
  CHECK_THAT(error_of(dir.write("f.off", "OFF\n3 11 0\n0 0 0\n1 0 0\n0 1 0\n" + std::string(11 * 8, ' '))),
             Contains("f.off:2: the header declares 11 faces, more than a mesh within the limit of 10"));
  std::string obj;
  for (int i = 0; i < 31; ++i) obj += "v 0 0 0\n";
  CHECK_THAT(error_of(dir.write("v.obj", obj)), Contains("v.obj:31: the file holds at least 31 vertices"));
  std::string obj_faces = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int i = 0; i < 11; ++i) obj_faces += "f 1 2 3\n";
  CHECK_THAT(error_of(dir.write("f.obj", obj_faces)), Contains("f.obj:14: the file holds at least 11 faces"));
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 31\nproperty float x\nproperty float y\n"
      "property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n";
  CHECK_THAT(error_of(dir.write("v.ply", ply + points)), Contains("v.ply:3: the header declares 31 vertices"));
  sfx::TriangleMesh big = sfx_test::cube();  // 12 triangles
  CHECK_THAT(error_of(dir.write("c.stl", sfx_test::to_binary_stl(big))),
             Contains("c.stl: the binary STL header declares 12 faces, more than"));
  CHECK_THAT(error_of(dir.write("a.stl", sfx_test::to_ascii_stl(big))), Contains("the file holds at least 11 faces"));
  // At the limit every format reads, and load_mesh applies the same limit.
  o.max_faces = 12;
  for (const auto& [name, content] :
       std::vector<std::pair<std::string, std::string>>{{"c.off", sfx_test::to_off(big)},
                                                        {"c.obj", sfx_test::to_obj(big)},
                                                        {"c.ply", sfx_test::to_binary_ply(big, false)},
                                                        {"c.stl", sfx_test::to_binary_stl(big)},
                                                        {"d.stl", sfx_test::to_ascii_stl(big)}})
    CHECK(sfx::load_mesh(dir.write(name, content), o).face_count() == 12);
  o.max_faces = 11;
  CHECK_THROWS_WITH(sfx::load_mesh(dir.file("c.obj"), o), Contains("the file holds at least 12 faces"));
  // Without a limit nothing changes.
  CHECK(sfx::read_polygon_soup(dir.file("v.obj")).vertices.size() == 31);
}

TEST_CASE("a decompression bomb is refused before it fills the memory", "[mesh_io]") {
  // 80 MiB of blanks deflate to ~80 KB: far beyond what mesh files compress to (SHREC: < 5:1).
  TempDir dir;
  const std::string path = sfx_test::write_gz(dir, "bomb.off.gz", "OFF\n" + std::string(80u << 20, ' '));
  CHECK_THROWS_WITH(sfx::read_polygon_soup(path), Contains("bomb.off.gz: the gzip data inflates to more than") &&
                                                      Contains("times its compressed size") &&
                                                      Contains("decompress it first"));
}

TEST_CASE("PLY keeps each coordinate's declared precision", "[mesh_io]") {
  // Coordinates no float can hold: binary doubles came back rounded to float (ulp ~1e-3 at 12345)
  // while OpenMesh parsed PLY files.
  sfx::TriangleMesh m = sfx_test::cube();
  for (auto& p : m.vertices) p = p * (1.0 / 3.0) + sfx::Vec3{0.1, -1e-7, 12345.678901234567};
  auto as_float = [](const sfx::Vec3& p) {
    return sfx::Vec3{double(float(p.x)), double(float(p.y)), double(float(p.z))};
  };
  std::vector<sfx::Vec3> floats;
  for (const auto& p : m.vertices) floats.push_back(as_float(p));
  REQUIRE(floats != m.vertices);
  for (const bool big : {false, true}) {
    INFO((big ? "big-endian" : "little-endian"));
    const std::string doubles = sfx_test::to_binary_ply(m, big, "double");
    CHECK(sfx::read_polygon_soup_from_memory(doubles, "ply", "d.ply").vertices == m.vertices);
    // Floats are widened exactly: the values OpenMesh gave before.
    CHECK(sfx::read_polygon_soup_from_memory(sfx_test::to_binary_ply(m, big, "float"), "ply", "f.ply").vertices ==
          floats);
  }
  // Ascii: a double property gives the double its text names, a float one the nearest float (as
  // a binary file holding the same values).
  CHECK(sfx::read_polygon_soup_from_memory(sfx_test::to_ascii_ply(m, "double"), "ply", "d.ply").vertices == m.vertices);
  CHECK(sfx::read_polygon_soup_from_memory(sfx_test::to_ascii_ply(m, "float"), "ply", "f.ply").vertices == floats);
  // Integer coordinates of every width, signed and not, both byte orders.
  sfx::TriangleMesh ints = sfx_test::cube();
  for (auto& p : ints.vertices) p = p * 100.0 + sfx::Vec3{-50, 7, 20};
  for (const char* type : {"short", "int", "char"})
    for (const bool big : {false, true}) {
      INFO(type << (big ? " big-endian" : " little-endian"));
      CHECK(sfx::read_polygon_soup_from_memory(sfx_test::to_binary_ply(ints, big, type), "ply", "i.ply").vertices ==
            ints.vertices);
    }
  for (auto& p : ints.vertices) p = p + sfx::Vec3{50, 0, 0};  // unsigned: no negative coordinates
  for (const char* type : {"uchar", "ushort", "uint"})
    CHECK(sfx::read_polygon_soup_from_memory(sfx_test::to_binary_ply(ints, true, type), "ply", "u.ply").vertices ==
          ints.vertices);
}

TEST_CASE("PLY: ascii files give vertex and face lines", "[mesh_io]") {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const sfx::PolygonSoup soup = sfx::read_polygon_soup_from_memory(ply, "ply", "t.ply");
  CHECK(soup.vertex_lines == std::vector<std::size_t>{10, 11, 13, 14});
  CHECK(soup.face_lines == std::vector<std::size_t>{15, 16, 17, 18});
  CHECK(soup.normals.empty());  // a mesh keeps no normals, even where the file has them
  // Binary files have no lines.
  const sfx::PolygonSoup binary =
      sfx::read_polygon_soup_from_memory(sfx_test::to_binary_ply(sfx_test::tetrahedron(), false), "ply", "b.ply");
  CHECK(binary.vertex_lines.empty());
  CHECK(binary.face_lines.empty());
}

TEST_CASE("PLY elements and properties sfx does not use are skipped, lists included", "[mesh_io]") {
  // OpenMesh 9.0 read each of these layouts shifted or garbled, without an error, so sfx used to
  // refuse them; its own reader takes them.
  const sfx::TriangleMesh tet = sfx_test::tetrahedron();
  auto check_tet = [&](const sfx::PolygonSoup& soup) {
    REQUIRE(soup.vertices == tet.vertices);
    REQUIRE(soup.faces.size() == 4);
    for (std::size_t f = 0; f < 4; ++f)
      CHECK(soup.faces[f] == std::vector<sfx::VertexId>(tet.triangles[f].begin(), tet.triangles[f].end()));
  };
  for (const bool big : {false, true}) {
    INFO((big ? "big-endian" : "little-endian"));
    auto v = [big](double x, const char* type) { return sfx_test::ply_binary_value(x, type, big); };
    std::string ply = std::string("ply\r\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0  \ncomment made by hand end_header\nelement material 1\nproperty float k\n"
                      "property list uint short names\nelement vertex 4\nproperty float x\nproperty float quality\n"
                      "property list uchar float uv\nproperty float y\nproperty double nx\nproperty float z   \n"
                      "element face 4\nproperty int flags\nproperty list ushort uint vertex_indices\n"
                      "property list char double weights\nproperty uchar red \nelement edge 2\n"
                      "property list int int vertex_indices\nend_header\n";
    ply += v(0.25, "float") + v(3, "uint") + v(-1, "short") + v(2, "short") + v(3, "short");
    for (const auto& p : tet.vertices)
      ply += v(p.x, "float") + v(9, "float") + v(2, "uchar") + v(0.5, "float") + v(0.5, "float") + v(p.y, "float") +
             v(7, "double") + v(p.z, "float");
    for (const auto& t : tet.triangles)
      ply += v(77, "int") + v(3, "ushort") + v(t[0], "uint") + v(t[1], "uint") + v(t[2], "uint") + v(1, "char") +
             v(0.5, "double") + v(5, "uchar");
    ply += v(2, "int") + v(0, "int") + v(1, "int") + v(0, "int");  // the second edge's list is empty
    check_tet(sfx::read_polygon_soup_from_memory(ply, "ply", "hand.ply"));
  }
  const std::string v4 = "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  SECTION("ascii: a face property before vertex_indices, a second list, a uint count, extra elements") {
    check_tet(sfx::read_polygon_soup_from_memory(
        "ply\nformat ascii 1.0\nelement camera 1\nproperty list uchar float view\n" + v4 +
            "element face 4\nproperty int flags\nproperty list uint int vertex_indices\nproperty list uchar float "
            "stuff\nelement edge 1\nproperty int a\nend_header\n2 0.5 -1e30\n" +
            body + "7 3 0 2 1 0\n7 3 0 1 3 2 9 9\n-7 3 0 3 2 1 nan\n7 3 1 2 3 0\n5\n",
        "ply", "before.ply"));
  }
  SECTION("faces before vertices") {
    check_tet(sfx::read_polygon_soup_from_memory(
        "ply\nformat ascii 1.0\nelement face 4\nproperty list uchar int vertex_index\n" + v4 +
            "end_header\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n" + body,
        "ply", "faces_first.ply"));
  }
}
