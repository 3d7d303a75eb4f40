// read_point_cloud (XYZ/PWN and PLY, ascii and binary) and load_preprocessed on files.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sfx/error.hpp>
#include <sfx/preprocess/degrade.hpp>
#include <sfx/preprocess/preprocess.hpp>
#include <sstream>

#include "preprocess_checks.hpp"
#include "support/shapes.hpp"
#include "support/temp_dir.hpp"

using namespace sfx;
using namespace sfx::testing;

namespace {

std::string error_of(const std::string& path) {
  try {
    read_point_cloud(path);
  } catch (const MeshError& e) {
    return e.what();
  }
  return {};
}

PolygonSoup sample(std::size_t count) {
  return degrade(normalize_copy(icosphere(3)),
                 {{"sample-points", params({{"count", static_cast<std::int64_t>(count)}, {"seed", std::int64_t{3}}})}});
}

}  // namespace

TEST_CASE("XYZ and PLY point clouds read back the points and normals written") {
  const TempDir dir("point-cloud");
  const PolygonSoup cloud = sample(200);
  std::ostringstream xyz, ply_ascii;
  xyz.precision(17);
  ply_ascii.precision(17);
  xyz << "# sampled sphere\n\n";
  ply_ascii << "ply\nformat ascii 1.0\ncomment test\nelement vertex " << cloud.vertices.size()
            << "\nproperty double x\nproperty double y\nproperty double z\nproperty float intensity\n"
               "property double nx\nproperty double ny\nproperty double nz\nelement face 0\n"
               "property list uchar int vertex_indices\nend_header\n";
  std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(cloud.vertices.size()) +
                       "\nproperty double x\nproperty double y\nproperty double z\nproperty float nx\n"
                       "property float ny\nproperty float nz\nend_header\n";
  for (std::size_t i = 0; i < cloud.vertices.size(); ++i) {
    const Vec3 &p = cloud.vertices[i], &n = cloud.normals[i];
    xyz << p.x << ' ' << p.y << ' ' << p.z << ' ' << n.x << ' ' << n.y << ' ' << n.z << '\n';
    ply_ascii << p.x << ' ' << p.y << ' ' << p.z << " 7 " << n.x << ' ' << n.y << ' ' << n.z << '\n';
    const double d[3] = {p.x, p.y, p.z};
    const float f[3] = {static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)};
    binary.append(reinterpret_cast<const char*>(d), sizeof d);  // the test machine is little-endian
    binary.append(reinterpret_cast<const char*>(f), sizeof f);
  }
  for (const std::string& file :
       {dir.write("a.xyz", xyz.str()), dir.write("a.ply", ply_ascii.str()), dir.write("b.ply", binary)}) {
    INFO(file);
    const PolygonSoup read = read_point_cloud(file);
    REQUIRE(read.vertices.size() == cloud.vertices.size());
    REQUIRE(read.faces.empty());
    for (std::size_t i = 0; i < read.vertices.size(); ++i) {
      REQUIRE(read.vertices[i] == cloud.vertices[i]);
      REQUIRE(norm(read.normals[i] - cloud.normals[i]) < 1e-6);  // float normals in b.ply
    }
  }
  CHECK(read_point_cloud(dir.write("c.xyz", xyz.str())).vertex_lines.front() == 3);
  CHECK(read_point_cloud(dir.file("a.ply")).vertex_lines.front() == 15);  // after the 14 header lines
}

TEST_CASE("PLY point clouds share the mesh reader: either byte order, other elements and lists skipped") {
  const TempDir dir("point-cloud");
  const PolygonSoup cloud = sample(50);
  auto be = [](auto value) {  // big-endian bytes of a float or double
    std::string s(sizeof value, '\0');
    std::memcpy(&s[0], &value, sizeof value);
    return std::string(s.rbegin(), s.rend());  // the test machine is little-endian
  };
  std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement scan 1\nproperty list uchar uchar id\n"
      "element vertex " +
      std::to_string(cloud.vertices.size()) +
      "\nproperty double nx\nproperty double ny\nproperty double nz\nproperty list uchar float uv\n"
      "property double x\nproperty double y\nproperty double z\nelement face 0\n"
      "property list uchar int vertex_indices\nend_header\n";
  ply += std::string("\2ab");
  for (std::size_t i = 0; i < cloud.vertices.size(); ++i) {
    const Vec3 &p = cloud.vertices[i], &n = cloud.normals[i];
    ply += be(n.x) + be(n.y) + be(n.z) + "\1" + be(0.5f) + be(p.x) + be(p.y) + be(p.z);
  }
  const PolygonSoup read = read_point_cloud(dir.write("be.ply", ply));
  CHECK(read.vertices == cloud.vertices);  // doubles, exactly
  CHECK(read.normals == cloud.normals);
  CHECK(read.faces.empty());
  CHECK(read.vertex_lines.empty());  // binary: no lines

  // A non-finite normal is refused where it stands.
  std::string nan = ply;
  const std::size_t ny3 = nan.find("end_header\n") + 11 + 3 + 3 * (6 * 8 + 5) + 8;
  nan.replace(ny3, 8, be(std::nan("")));
  CHECK_THAT(error_of(dir.write("nan.ply", nan)), Catch::Contains("nan.ply: vertex 3 (byte " + std::to_string(ny3) +
                                                                  "): property 'ny' is not a finite "
                                                                  "number"));
  CHECK_THAT(error_of(dir.write("empty.ply",
                                "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                                "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                                "end_header\n")),
             Catch::Contains("empty.ply:3: element 'vertex' is empty: the point cloud has no points"));
  CHECK_THAT(error_of(dir.write("inf.ply",
                                "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                                "end_header\n0 0 0 0 0 1\n0 0 0 0 inf 1\n")),
             Catch::Contains("inf.ply:12: vertex 1: 'inf' (property 'ny') is not a finite number"));
}

TEST_CASE("malformed point clouds are refused with the file and line") {
  const TempDir dir("point-cloud");
  CHECK_THAT(error_of(dir.write("a.xyz", "0 0 0 0 0 1\n1 2 3\n")),
             Catch::Contains("a.xyz:2: expected 6 numbers") && Catch::Contains("need normals"));
  CHECK_THAT(error_of(dir.write("b.xyz", "0 0 0 0 0 1\n\n0 0 x 0 0 1\n")), Catch::Contains("b.xyz:3: field 3 'x'"));
  CHECK_THAT(error_of(dir.write("c.xyz", "# nothing\n")), Catch::Contains("no points"));
  CHECK_THAT(error_of(dir.write("d.ply",
                                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                "property float z\nend_header\n0 0 0\n")),
             Catch::Contains("no 'nx' property"));
  CHECK_THAT(error_of(dir.write("e.ply",
                                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                                "element face 1\nproperty list uchar int vertex_indices\nend_header\n")),
             Catch::Contains("e.ply:10: element 'face' with 1 entries"));
  CHECK_THAT(error_of(dir.write("f.ply",
                                "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
                                "property float y\nproperty float z\nproperty float nx\nproperty float ny\n"
                                "property float nz\nend_header\nshort")),
             Catch::Contains("f.ply:3: the header declares 2 vertex elements but only 5 bytes follow"));
  CHECK_THAT(error_of(dir.write("g.obj", "v 0 0 0\n")), Catch::Contains("unknown point cloud format '.obj'"));
  CHECK_THAT(error_of(dir.file("missing.xyz")), Catch::Contains("no such file"));
}

TEST_CASE("load_preprocessed reads a point cloud when from-points comes first, a mesh otherwise") {
  const TempDir dir("point-cloud");
  const PolygonSoup cloud = sample(3000);
  std::ostringstream xyz;
  xyz.precision(17);
  for (std::size_t i = 0; i < cloud.vertices.size(); ++i)
    xyz << cloud.vertices[i].x << ' ' << cloud.vertices[i].y << ' ' << cloud.vertices[i].z << ' ' << cloud.normals[i].x
        << ' ' << cloud.normals[i].y << ' ' << cloud.normals[i].z << '\n';
  const std::string file = dir.write("sphere.pwn", xyz.str());
  PreprocessReport report;
  const TriangleMesh mesh = load_preprocessed(file, {step("from-points")}, {}, &report);
  CHECK(manifold_problem(mesh).empty());
  CHECK(mesh.source == file);
  REQUIRE(report.steps.size() == 1);
  CHECK_THROWS_WITH(load_preprocessed(file, {step("orient")}), Catch::Contains("add `from-points` as the first"));

  // A mesh file with a hole: refused without fill-holes (with the remedy), repaired with it.
  const TriangleMesh sphere = icosphere(3);
  PolygonSoup holed = degrade(sphere, {{"punch-holes", params({{"count", std::int64_t{1}}, {"max_radius", 0.04}})}});
  std::ostringstream off;
  off.precision(17);
  off << "OFF\n" << holed.vertices.size() << ' ' << holed.faces.size() << " 0\n";
  for (const Vec3& p : holed.vertices) off << p.x << ' ' << p.y << ' ' << p.z << '\n';
  for (const auto& f : holed.faces) off << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  const std::string holed_file = dir.write("holed.off", off.str());
  CHECK_THROWS_WITH(load_mesh(holed_file), Catch::Contains("boundary edge"));
  CHECK_THROWS_WITH(load_preprocessed(holed_file, {step("orient")}),
                    Catch::Contains("holed.off") && Catch::Contains("boundary-edges: add `fill-holes`"));
  const TriangleMesh filled = load_preprocessed(holed_file, {step("orient"), step("fill-holes")});
  CHECK(manifold_problem(filled).empty());
  CHECK(mesh_genus(filled) == 0);
}
