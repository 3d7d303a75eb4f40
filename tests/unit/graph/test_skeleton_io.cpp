// OBJ centerlines and PLY region colourings, read back and compared with the graph.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <sfx/error.hpp>
#include <sfx/graph/skeleton.hpp>

#include "support/shapes.hpp"

using namespace sfx;
using namespace sfx::testing;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const auto dir = fs::path(SFX_BINARY_DIR) / "test-output" / "graph";
  fs::create_directories(dir);
  const auto path = dir / name;
  fs::remove(path);
  return path;
}

std::vector<std::string> lines_of(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}
}  // namespace

TEST_CASE("face_regions puts each face in the region of its centroid value", "[skeleton][io]") {
  const auto mesh = capsule(0.3, 1.2, 32, 16, 64);
  const auto f = height_field(mesh, {0, 0, 1});
  const auto g = build_skeletal_graph(mesh, f);
  const auto regions = face_regions(mesh, f, g);
  REQUIRE(regions.size() == mesh.face_count());
  std::size_t whole = 0;
  for (std::size_t t = 0; t < mesh.face_count(); ++t) {
    const auto& tri = mesh.triangles[t];
    const double c = (f[tri[0]] + f[tri[1]] + f[tri[2]]) / 3;
    const auto& region = g.nodes[regions[t]];
    const auto k = region.interval;
    if (k > 0) CHECK(c >= g.levels[k - 1]);
    if (k < g.levels.size()) CHECK(c < g.levels[k]);
    // A face inside one interval lies in the region that owns its vertices.
    const auto lo = std::min({f[tri[0]], f[tri[1]], f[tri[2]]}), hi = std::max({f[tri[0]], f[tri[1]], f[tri[2]]});
    if ((k == 0 || lo >= g.levels[k - 1]) && (k == g.levels.size() || hi < g.levels[k])) {
      ++whole;
      for (auto v : tri) CHECK(std::binary_search(region.mesh_vertices.begin(), region.mesh_vertices.end(), v));
    }
  }
  CHECK(whole > mesh.face_count() / 2);

  // A graph from another field does not describe this mesh.
  const auto other = build_skeletal_graph(mesh, f, SkeletonSettings{3, {}, true, 8});
  const auto x = height_field(mesh, {1, 0, 0});
  CHECK_THROWS_AS(face_regions(mesh, x, g), Error);
  CHECK_NOTHROW(face_regions(mesh, f, other));
}

TEST_CASE("skeleton OBJ has a vertex per node and a line per arc", "[skeleton][io]") {
  const auto mesh = torus(1.0, 0.4, 48, 24);
  const auto f = height_field(mesh, {1, 0, 0});
  const auto g = build_skeletal_graph(mesh, f);
  for (bool contours : {false, true}) {
    const auto path = scratch(contours ? "torus_contours.obj" : "torus.obj");
    write_skeleton_obj(g, path.string(), contours);
    CHECK_FALSE(fs::exists(path.string() + ".tmp"));
    std::vector<Vec3> v;
    std::vector<std::vector<std::size_t>> l;
    for (const auto& line : lines_of(path)) {
      std::istringstream in(line);
      std::string tag;
      in >> tag;
      if (tag == "v") {
        Vec3 p;
        in >> p.x >> p.y >> p.z;
        v.push_back(p);
      } else if (tag == "l") {
        l.emplace_back();
        for (std::size_t i = 0; in >> i;) l.back().push_back(i);
      }
    }
    std::size_t points = 0;
    for (const auto& arc : g.arcs) points += arc.polyline.size();
    CHECK(v.size() == g.node_count() + (contours ? points : 0));
    REQUIRE(l.size() == g.arc_count() * (contours ? 2 : 1));
    for (std::size_t n = 0; n < g.node_count(); ++n) CHECK(distance(v[n], g.nodes[n].barycenter) < 1e-9);
    for (std::size_t a = 0; a < g.arc_count(); ++a) {
      CHECK(l[a] == std::vector<std::size_t>{g.arcs[a].lower + 1, g.arcs[a].upper + 1});
    }
    if (contours) {
      for (std::size_t a = 0; a < g.arc_count(); ++a) {
        const auto& line = l[g.arc_count() + a];
        CHECK(line.size() == g.arcs[a].polyline.size() + 1);
        CHECK(line.front() == line.back());
        for (auto i : line) CHECK(i <= v.size());
      }
    }
  }
  CHECK_THROWS_WITH(write_skeleton_obj(g, "/nonexistent-dir/x.obj"), Catch::Contains("/nonexistent-dir/x.obj"));
}

TEST_CASE("region PLY colours every face by its region, one colour per region", "[skeleton][io]") {
  const auto mesh = genus_surface(2);
  const auto f = height_field(mesh, {1, 0, 0});
  const auto g = build_skeletal_graph(mesh, f);
  const auto path = scratch("genus2_regions.ply");
  write_region_ply(mesh, f, g, path.string());
  CHECK_FALSE(fs::exists(path.string() + ".tmp"));
  const auto lines = lines_of(path);
  REQUIRE(lines.size() > 12);
  CHECK(lines[0] == "ply");
  CHECK(lines[1] == "format ascii 1.0");
  std::size_t header = 0;
  while (header < lines.size() && lines[header] != "end_header") ++header;
  REQUIRE(header < lines.size());
  CHECK(std::find(lines.begin(), lines.end(), "element face " + std::to_string(mesh.face_count())) != lines.end());
  REQUIRE(lines.size() == header + 1 + mesh.vertex_count() + mesh.face_count());
  const auto regions = face_regions(mesh, f, g);
  std::map<NodeId, std::tuple<int, int, int>> color_of;
  std::set<std::tuple<int, int, int>> colors;
  for (std::size_t t = 0; t < mesh.face_count(); ++t) {
    std::istringstream in(lines[header + 1 + mesh.vertex_count() + t]);
    int n, a, b, c, r, gr, bl;
    in >> n >> a >> b >> c >> r >> gr >> bl;
    REQUIRE(in);
    CHECK(n == 3);
    CHECK(VertexId(a) == mesh.triangles[t][0]);
    const auto color = std::make_tuple(r, gr, bl);
    auto [it, fresh] = color_of.emplace(regions[t], color);
    CHECK(it->second == color);  // one colour per region
    if (fresh) colors.insert(color);
  }
  CHECK(colors.size() == color_of.size());  // distinct colours
  CHECK(color_of.size() > 10);
  CHECK_THROWS_AS(write_region_ply(mesh, f, g, "/nonexistent-dir/x.ply"), Error);
}
