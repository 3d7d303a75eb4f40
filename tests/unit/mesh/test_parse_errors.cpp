// Malformed files of every format: each is refused with a message naming the file, the line or
// element, and what is wrong (never a crash, a hang or a silently altered mesh).
#include <catch2/catch.hpp>

#include <cmath>

#include <sfx/error.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "mesh_test_support.hpp"

using Catch::Contains;
using sfx_test::TempDir;

namespace {

const char* kTetOff = "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

// The MeshError message for reading `content` as file `name`.
std::string error_for(const TempDir& dir, const std::string& name, const std::string& content) {
  const std::string path = dir.write(name, content);
  try {
    sfx::read_polygon_soup(path);
  } catch (const sfx::MeshError& e) {
    return e.what();
  }
  FAIL("no MeshError for " << name);
  return {};
}

}  // namespace

TEST_CASE("files that cannot be read at all", "[mesh_io][errors]") {
  TempDir dir;
  CHECK_THROWS_WITH(sfx::read_polygon_soup(dir.file("missing.off")), Contains("missing.off: no such file"));
  CHECK_THROWS_WITH(sfx::read_polygon_soup(dir.file("")), Contains("not a regular file"));
  CHECK_THROWS_WITH(sfx::read_polygon_soup(dir.write("m.xyz", "OFF\n")),
                    Contains("unknown mesh format '.xyz'") && Contains(".off, .obj, .ply, .stl"));
  CHECK_THROWS_WITH(sfx::read_polygon_soup(dir.write("noext", "OFF\n")), Contains("(no extension)"));
}

TEST_CASE("OFF syntax errors", "[mesh_io][errors]") {
  TempDir dir;
  CHECK_THAT(error_for(dir, "empty.off", ""), Contains("empty.off: the file is empty"));
  CHECK_THAT(error_for(dir, "blank.off", "  \n\n# only a comment\n"), Contains("the file is empty"));
  CHECK_THAT(error_for(dir, "notoff.off", "PLY\n1 2 3\n"), Contains("notoff.off:1: not an OFF file"));
  CHECK_THAT(error_for(dir, "binary.off", "OFF BINARY\n"), Contains("binary OFF is not supported"));
  CHECK_THAT(error_for(dir, "nocounts.off", "OFF\n"), Contains("ends after the header"));
  CHECK_THAT(error_for(dir, "badcounts.off", "OFF\n4 x 0\n"), Contains("badcounts.off:2: bad counts line: 'x'"));
  // Truncated: the header promises 4 vertices and 4 faces.
  CHECK_THAT(error_for(dir, "cut_vertices.off", "OFF\n4 4 6\n0 0 0\n1 0 0\n"),
             Contains("cut_vertices.off") && Contains("cannot hold them"));
  CHECK_THAT(error_for(dir, "cut_padded.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n" + std::string(40, ' ')),
             Contains("cut_padded.off:5: the file ends after 2 of the 3 vertices declared on line 2"));
  const std::string cut_faces = std::string(kTetOff).substr(0, std::string(kTetOff).rfind("3 0 3 2"));
  CHECK_THAT(error_for(dir, "cut_faces.off", cut_faces + "\n\n\n\n\n\n\n\n\n\n\n\n\n\n"),
             Contains("the file ends after 2 of the 4 faces declared on line 2") && Contains("truncated"));
  // The header count is smaller than the body: data after the last face.
  CHECK_THAT(error_for(dir, "extra.off", std::string(kTetOff) + "3 0 1 2\n"),
             Contains("extra.off:11: unexpected data '3' after the last of the 4 faces declared on line 2"));
  // Too many vertices declared: faces would be read as vertices, then the file runs out.
  CHECK_THAT(error_for(dir, "more_vertices.off",
                       "OFF\n6 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"),
             Contains("more_vertices.off:11: the file ends after 2 of the 4 faces declared on line 2"));
  CHECK_THAT(error_for(dir, "garbage_vertex.off",
                       "OFF\n4 4 6\n0 0 0\n1 zero 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n"
                       "3 0 3 2\n3 1 2 3\n"),
             Contains("garbage_vertex.off:4: vertex 1: 'zero' is not a number"));
  CHECK_THAT(error_for(dir, "huge_vertex.off",
                       "OFF\n4 4 6\n0 0 0\n1 1e400 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n"
                       "3 0 3 2\n3 1 2 3\n"),
             Contains("huge_vertex.off:4: vertex 1: '1e400' is out of the range of a double"));
  // A control byte is shown, not sent to the terminal (a NUL cut the message short).
  CHECK_THAT(error_for(dir, "nul.off",
                       std::string("OFF\n4 4 6\n0 0 0\n1 z") + '\0' +
                           "z 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"),
             Contains("vertex 1: 'z\\x00z' is not a number"));
  CHECK_THAT(error_for(dir, "short_vertex.off",
                       "OFF\n4 4 6\n0 0 0\n1 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n"
                       "3 0 3 2\n3 1 2 3\n"),
             Contains("short_vertex.off:4: vertex 1 has only 2 of its 3 values"));
  CHECK_THAT(error_for(dir, "garbage_face.off",
                       "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 x\n"
                       "3 0 3 2\n3 1 2 3\n"),
             Contains("garbage_face.off:8: face 1: vertex index 'x' is not an integer"));
  CHECK_THAT(error_for(dir, "trailing.off",
                       "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1 junk\n3 0 1 3\n"
                       "3 0 3 2\n3 1 2 3\n"),
             Contains("trailing.off:7: face 0: unexpected token 'junk'"));
  CHECK_THAT(error_for(dir, "short_face.off",
                       "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2\n3 0 1 3\n"
                       "3 0 3 2\n3 1 2 3\n"),
             Contains("short_face.off:7: face 0 declares 3 vertices but only 2 indices follow"));
  CHECK_THAT(error_for(dir, "negative.off",
                       "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 -1\n3 0 1 3\n"
                       "3 0 3 2\n3 1 2 3\n"),
             Contains("negative.off:7: face 0: vertex index -1 is negative"));
  // A header count no file of this size can hold is refused before anything is allocated.
  CHECK_THAT(error_for(dir, "huge.off", "OFF\n4000000000 1 0\n0 0 0\n"),
             Contains("declares 4000000000 vertices but only") && Contains("bytes follow"));
  CHECK_THAT(error_for(dir, "toolarge.off", "OFF\n99999999999 1 0\n"), Contains("exceed 2^32 - 1"));
}

TEST_CASE("OBJ syntax errors", "[mesh_io][errors]") {
  TempDir dir;
  CHECK_THAT(error_for(dir, "empty.obj", "# nothing\n"), Contains("empty.obj: the file is empty"));
  CHECK_THAT(error_for(dir, "garbage.obj", "v 0 0 0\nv 1 0 0\nv 0 1 O\nf 1 2 3\n"),
             Contains("garbage.obj:3: vertex 2: 'O' is not a number"));
  CHECK_THAT(error_for(dir, "short.obj", "v 0 0\n"), Contains("short.obj:1: vertex 0 has 2 coordinates"));
  CHECK_THAT(error_for(dir, "zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"),
             Contains("zero.obj:4: face 0: vertex index 0 is invalid; OBJ indices start at 1"));
  CHECK_THAT(error_for(dir, "relative.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\n"),
             Contains("relative.obj:3: face 0: relative index -3 refers before the first vertex"));
  CHECK_THAT(error_for(dir, "badref.obj", "v 0 0 0\nf 1 a/2 3\n"), Contains("'a/2' is not a vertex reference"));
  CHECK_THAT(error_for(dir, "curve.obj", "v 0 0 0\ncstype bspline\n"),
             Contains("curve.obj:2: free-form geometry statement 'cstype' is not supported"));
  CHECK_THAT(error_for(dir, "unknown.obj", "v 0 0 0\nvertex 1 2 3\n"),
             Contains("unknown.obj:2: unknown OBJ statement 'vertex'"));
}

TEST_CASE("PLY syntax and structure errors", "[mesh_io][errors]") {
  TempDir dir;
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n";  // body starts on line 10
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const std::string faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  REQUIRE_NOTHROW(sfx::read_polygon_soup(dir.write("ok.ply", header + vertices + faces)));

  CHECK_THAT(error_for(dir, "empty.ply", ""), Contains("empty.ply: the file is empty"));
  CHECK_THAT(error_for(dir, "magic.ply", "plx\n"), Contains("not a PLY file"));
  CHECK_THAT(error_for(dir, "noend.ply", "ply\nformat ascii 1.0\nelement vertex 4\n"),
             Contains("no 'end_header' line"));
  CHECK_THAT(error_for(dir, "format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n"),
             Contains("format.ply:2: unknown PLY format 'binary_middle_endian'"));
  CHECK_THAT(error_for(dir, "noface.ply",
                       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                       "property float z\nend_header\n0 0 0\n"),
             Contains("no 'face' element (a point cloud is not a mesh") && Contains("`from-points`"));
  CHECK_THAT(error_for(dir, "cut.ply", header + vertices + "3 0 2 1\n"),
             Contains("cut.ply:15: the file ends after 1 of the 4 face elements declared on line 7"));
  CHECK_THAT(error_for(dir, "garbage.ply", header + "0 0 0\n1 0 0\n0 one 0\n0 0 1\n" + faces),
             Contains("garbage.ply:12: vertex 2: 'one'") && Contains("is not a number"));
  CHECK_THAT(error_for(dir, "nan.ply", header + "0 0 0\n1 0 0\n0 nan 0\n0 0 1\n" + faces),
             Contains("nan.ply:12: vertex 2: 'nan' (property 'y') is not a finite number"));
  CHECK_THAT(error_for(dir, "extra.ply", header + vertices + faces + "3 0 1 2\n"),
             Contains("extra.ply:18: unexpected data '3' after the last element"));
  CHECK_THAT(error_for(dir, "longline.ply", header + "0 0 0 7\n1 0 0\n0 1 0\n0 0 1\n" + faces),
             Contains("longline.ply:10: vertex 0: unexpected '7' after the declared properties"));
  CHECK_THAT(error_for(dir, "negative.ply", header + vertices + "3 0 2 -1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"),
             Contains("negative.ply:14: face 0: vertex index -1 is negative"));
  // Out-of-range indices are located here: OpenMesh reads them into an int, so 5000000000 used to
  // reach the validation as 4294967295 and derail the rest of its line.
  CHECK_THAT(error_for(dir, "range.ply", header + vertices + "3 0 2 1\n3 0 1 4\n3 0 3 2\n3 1 2 3\n"),
             Contains("range.ply:15: face 1: vertex index 4 is out of range: the header declares 4 vertices "
                      "(line 3), so indices run from 0 to 3"));
  CHECK_THAT(error_for(dir, "range64.ply", header + vertices + "3 0 2 1\n3 0 1 3\n3 0 3 5000000000\n3 1 2 3\n"),
             Contains("range64.ply:16: face 2: vertex index 5000000000 is out of range"));

  // Binary bodies: the byte layout must match the header exactly.
  const std::string binary = sfx_test::to_binary_ply(sfx_test::tetrahedron(), false);
  REQUIRE_NOTHROW(sfx::read_polygon_soup(dir.write("ok_binary.ply", binary)));
  CHECK_THAT(error_for(dir, "cut_binary.ply", binary.substr(0, binary.size() - 5)),
             Contains("cut_binary.ply: the file ends inside face 3") && Contains("truncated"));
  CHECK_THAT(error_for(dir, "extra_binary.ply", binary + "xyz"),
             Contains("3 bytes follow the last element; the header counts do not match the body"));
  std::string huge = binary;
  huge.replace(huge.find("element face 4"), 14, "element face 9999999");
  CHECK_THAT(error_for(dir, "huge_binary.ply", huge), Contains("declares 9999999 face elements"));
  for (const bool big : {false, true}) {
    sfx::TriangleMesh bad = sfx_test::tetrahedron();
    bad.triangles[2][1] = 4;
    const std::string name = big ? "range_be.ply" : "range_le.ply";
    const std::string body = sfx_test::to_binary_ply(bad, big);
    // Face 2's second index: 4 faces of 13 bytes after 4 vertices of 24, then 1 + 4 bytes in.
    const std::size_t byte = body.find("end_header\n") + 11 + 4 * 24 + 2 * 13 + 1 + 4;
    CHECK_THAT(error_for(dir, name, body),
               Contains(name + ": face 2 (byte " + std::to_string(byte) + "): vertex index 4 is out of range"));
    bad.triangles[2][1] = 0xFFFFFFFFu;  // -1 as a signed int
    CHECK_THAT(error_for(dir, name, sfx_test::to_binary_ply(bad, big)),
               Contains(name + ": face 2 (byte " + std::to_string(byte) +
                        "): vertex index -1 is negative; PLY "
                        "indices are 0-based"));
  }
}

TEST_CASE("PLY values outside what their type or role allows", "[mesh_io][errors]") {
  TempDir dir;
  const std::string vertex = "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string face = "element face 4\nproperty list uchar int vertex_indices\n";
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const std::string faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string ascii = "ply\nformat ascii 1.0\n";
  CHECK_THAT(error_for(dir, "float.ply", ascii + vertex + face + "end_header\n0 0 0\n1e39 0 0\n0 1 0\n0 0 1\n" + faces),
             Contains("float.ply:11: vertex 1: '1e39' (property 'x') is beyond the range of a float") &&
                 Contains("declare the property as double"));
  CHECK_THAT(
      error_for(dir, "colour.ply",
                ascii + vertex + face + "property uchar red\nend_header\n" + vertices +
                    "3 0 2 1 255\n3 0 1 3 256\n3 0 3 2 0\n3 1 2 3 0\n"),
      Contains("colour.ply:16: face 1: '256' (property 'red') is out of the range of its type uchar (0 to 255)"));
  CHECK_THAT(error_for(dir, "half.ply",
                       ascii + vertex + face + "property int flag\nend_header\n" + vertices +
                           "3 0 2 1 1.5\n3 0 1 3 0\n3 0 3 2 0\n3 1 2 3 0\n"),
             Contains("half.ply:15: face 0: '1.5' (property 'flag') is not an integer"));
  CHECK_THAT(error_for(dir, "count.ply",
                       ascii + vertex + face + "end_header\n" + vertices + "3 0 2 1\n300 0 1 3\n3 0 3 2\n3 1 2 3\n"),
             Contains("count.ply:15: face 1: the list length 300 of 'vertex_indices' is out of the range of its type "
                      "uchar"));
  CHECK_THAT(error_for(dir, "inf.ply", ascii + vertex + face + "end_header\n0 0 0\n1 0 0\n0 -inf 0\n0 0 1\n" + faces),
             Contains("inf.ply:12: vertex 2: '-inf' (property 'y') is not a finite number"));
  CHECK_THAT(error_for(dir, "twice.ply", ascii + vertex + "property double y\n" + face + "end_header\n"),
             Contains("twice.ply:3: element 'vertex': property 'y' is declared twice"));
  CHECK_THAT(error_for(dir, "twice_v.ply", ascii + vertex + face + vertex + "end_header\n"),
             Contains("twice_v.ply:9: element 'vertex' is declared twice (first on line 3)"));
  CHECK_THAT(error_for(dir, "list_x.ply",
                       ascii + "element vertex 1\nproperty list uchar float x\nproperty float y\nproperty float z\n" +
                           face + "end_header\n"),
             Contains("list_x.ply:3: element 'vertex': property 'x' is a list; expected a number"));
  CHECK_THAT(error_for(dir, "no_z.ply",
                       ascii + "element vertex 1\nproperty float x\nproperty float y\n" + face + "end_header\n"),
             Contains("no_z.ply:3: element 'vertex' has no 'z' property"));
  CHECK_THAT(error_for(dir, "float_idx.ply",
                       ascii + vertex +
                           "element face 4\nproperty list uchar float vertex_indices\n"
                           "end_header\n"),
             Contains("float_idx.ply:7: element 'face': 'vertex_indices' holds floating-point values"));
  CHECK_THAT(error_for(dir, "format2.ply", ascii + "format ascii 1.0\n"), Contains("format2.ply:3: a second 'format'"));
  CHECK_THAT(error_for(dir, "nul.ply", ascii + std::string("comment\nel\0ement vertex 4\n", 26)),
             Contains("nul.ply:4: unknown PLY header keyword 'el\\x00ement'"));
  CHECK_THAT(error_for(dir, "idx.ply",
                       ascii + vertex + face + "end_header\n" + vertices + "3 0 2 1\n3 0 1 3\n3 0 x 2\n3 1 2 3\n"),
             Contains("idx.ply:16: face 2: 'x' (property 'vertex_indices') is not a number"));

  // Binary: the byte of the offending value.
  const std::string tet = sfx_test::to_binary_ply(sfx_test::tetrahedron(), true);
  std::string nan_y = tet;
  const std::size_t y2 = tet.find("end_header\n") + 11 + 2 * 24 + 8;  // vertex 2's y
  nan_y.replace(y2, 8, sfx_test::ply_binary_value(std::nan(""), "double", true));
  CHECK_THAT(error_for(dir, "nan_be.ply", nan_y),
             Contains("nan_be.ply: vertex 2 (byte " + std::to_string(y2) + "): property 'y' is not a finite number"));
  std::string list = "ply\nformat binary_little_endian 1.0\n" + vertex +
                     "element face 1\nproperty list char int vertex_indices\nend_header\n";
  for (int i = 0; i < 12; ++i) list += sfx_test::ply_binary_value(0, "float", false);
  const std::size_t count_byte = list.size();
  list += sfx_test::ply_binary_value(-3, "char", false);
  CHECK_THAT(error_for(dir, "neg_list.ply", list), Contains("neg_list.ply: face 0 (byte " + std::to_string(count_byte) +
                                                            "): the list length -3 of 'vertex_indices' is negative"));
}

TEST_CASE("STL syntax and structure errors", "[mesh_io][errors]") {
  TempDir dir;
  const std::string ascii = sfx_test::to_ascii_stl(sfx_test::tetrahedron());
  CHECK_THAT(error_for(dir, "empty.stl", ""), Contains("empty.stl: the file is empty"));
  const std::size_t second_endloop = ascii.find("    endloop", ascii.find("    endloop") + 1);
  CHECK_THAT(error_for(dir, "cut.stl", ascii.substr(0, second_endloop)),
             Contains("cut.stl:") && Contains("the file ends inside facet 1; the file is truncated"));
  CHECK_THAT(error_for(dir, "noend.stl", ascii.substr(0, ascii.find("endsolid"))),
             Contains("the file ends without 'endsolid'"));
  std::string quad = ascii;
  quad.insert(quad.find("    endloop"), "      vertex 5 5 5\n");
  CHECK_THAT(error_for(dir, "quad.stl", quad), Contains("quad.stl:7: facet 0 has more than three vertices"));
  std::string garbage = ascii;
  garbage.replace(garbage.find("vertex 1 0 0"), 12, "vertex 1 O 0");
  CHECK_THAT(error_for(dir, "garbage.stl", garbage), Contains("'O' is not a number"));

  const std::string binary = sfx_test::to_binary_stl(sfx_test::tetrahedron());
  CHECK_THAT(error_for(dir, "cut_binary.stl", binary.substr(0, binary.size() - 10)),
             Contains("binary STL header declares 4 triangles (284 bytes) but the file has 274 bytes") &&
                 Contains("truncated"));
  std::string undercount = binary;
  undercount[80] = 3;  // 4 records follow, the count says 3
  CHECK_THAT(error_for(dir, "undercount.stl", undercount),
             Contains("the file holds 4 whole 50-byte triangle records, so the count (bytes 80-83) is probably "
                      "wrong; rewrite it as 4") &&
                 !Contains("truncated"));
  CHECK_THAT(error_for(dir, "appended.stl", binary + "tail"),
             Contains("4 bytes follow the last declared triangle") && !Contains("truncated"));
  CHECK_THAT(error_for(dir, "tiny.stl", std::string(30, '\x01')), Contains("shorter than its 84-byte header"));
}

TEST_CASE("every truncation and random corruption is either read or refused with a MeshError", "[mesh_io][errors]") {
  TempDir dir;
  const sfx::TriangleMesh cube = sfx_test::cube();
  const std::vector<std::pair<std::string, std::string>> files = {{"c.off", sfx_test::to_off(cube)},
                                                                  {"c.obj", sfx_test::to_obj(cube)},
                                                                  {"c.ply", sfx_test::to_ascii_ply(cube)},
                                                                  {"c_le.ply", sfx_test::to_binary_ply(cube, false)},
                                                                  {"c_be.ply", sfx_test::to_binary_ply(cube, true)},
                                                                  {"c.stl", sfx_test::to_ascii_stl(cube)},
                                                                  {"cb.stl", sfx_test::to_binary_stl(cube)},
                                                                  {"c.off.gz", sfx_test::gzip(sfx_test::to_off(cube))}};
  std::uint32_t state = 12345;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  for (const auto& [name, content] : files) {
    INFO(name);
    const bool gz = name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0;
    const std::string format = name.substr(name.find('.') + 1, 3);
    std::size_t refused = 0, read = 0, tried = 0;
    auto attempt = [&](const std::string& bytes) {
      ++tried;
      try {
        // In memory, except for gzip (decompression is part of reading a file).
        const sfx::PolygonSoup soup = gz ? sfx::read_polygon_soup(dir.write(name, bytes))
                                         : sfx::read_polygon_soup_from_memory(bytes, format, name);
        sfx::validate_mesh(soup);  // must not crash on whatever was read
        ++read;
      } catch (const sfx::MeshError&) {
        ++refused;
      }
    };
    const std::size_t stride = gz ? 7 : 1;
    for (std::size_t len = 0; len < content.size(); len += stride) attempt(content.substr(0, len));
    for (int trial = 0; trial < (gz ? 60 : 300); ++trial) {
      std::string bytes = content;
      const int edits = 1 + static_cast<int>(next() % 3);
      for (int e = 0; e < edits; ++e) bytes[next() % bytes.size()] = static_cast<char>(next() & 0xff);
      attempt(bytes);
    }
    CHECK(refused > tried / 3);  // most truncations must be refused
    CHECK(read + refused == tried);
  }
}
