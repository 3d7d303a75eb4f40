// bbox-pair-1..3 on a box mesh whose minimal oriented bounding box is the box itself.
#include <catch2/catch.hpp>

#include <cmath>

#include <sfx/region_measures.hpp>

#include "measuring_support.hpp"

using namespace sfx;
using sfx::test::measure;

namespace {

// The box [-a,a] x [-b,b] x [-c,c] as 8 vertices and 12 outward triangles, mapped by `map`.
template <class Map>
TriangleMesh box_mesh(double a, double b, double c, Map map) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back(map(Vec3{(i & 1) ? a : -a, (i & 2) ? b : -b, (i & 4) ? c : -c}));
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

SkeletalGraph graph_with_embeddings(const std::vector<Vec3>& points) {
  SkeletalGraph g;
  for (const auto& p : points) {
    Region r;
    r.barycenter = p;
    r.vertices = {p};
    g.nodes.push_back(r);
  }
  return g;
}

// A rotation (unit quaternion (1, 2, 3, 4) / sqrt30) followed by a translation.
Vec3 rigid(const Vec3& p) {
  const double w = 1 / std::sqrt(30.0), x = 2 * w, y = 3 * w, z = 4 * w;
  const Vec3 q{x, y, z};
  const Vec3 t = cross(q, p) * 2.0;
  return p + t * w + cross(q, t) + Vec3{0.3, -0.7, 1.1};
}

}  // namespace

TEST_CASE("bbox-pair-k are distances to the nearer centre of the k-th smallest face pair", "[measuring][bbox]") {
  // Half extents 3, 2, 1: the faces normal to x have the smallest area (4*2*1 = 8), then those
  // normal to y (12), then z (24). So P1,2 = (+-3,0,0), P3,4 = (0,+-2,0), P5,6 = (0,0,+-1).
  const std::vector<Vec3> embed = {{0, 0, 0}, {2, 1, 0.5}, {-2.5, 0, 0}, {0, -1.5, -0.5}};
  // Hand-computed: pair 1 = min |b -(+-3,0,0)|, pair 2 = min |b - (0,+-2,0)|, pair 3 likewise in z.
  const std::vector<std::vector<double>> want = {
      {3, std::sqrt(1 + 1 + 0.25), 0.5, std::sqrt(9 + 2.25 + 0.25)},
      {2, std::sqrt(4 + 1 + 0.25), std::sqrt(6.25 + 4), std::sqrt(0.25 + 0.25)},
      {1, std::sqrt(4 + 1 + 0.25), std::sqrt(6.25 + 1), std::sqrt(2.25 + 0.25)}};

  auto check_all = [&](const TriangleMesh& mesh, const SkeletalGraph& g) {
    for (int k = 1; k <= 3; ++k) {
      INFO("bbox-pair-" << k);
      const std::string name = "bbox-pair-" + std::to_string(k);
      const auto got = measure(name, g, mesh);
      REQUIRE(got.size() == embed.size());
      // The box the framework shares through the mesh's context is the one computed without it.
      const ScalarField f;
      const auto context = make_mesh_context(mesh);
      CHECK(sfx::test::make_measure(name)->evaluate(SizeGraphInput{mesh, f, g, context.get()}) == got);
      for (std::size_t i = 0; i < got.size(); ++i) {
        INFO("node " << i);
        CHECK(got[i] == Approx(want[k - 1][i]).margin(1e-6));
      }
    }
  };
  SECTION("axis-aligned") {
    check_all(box_mesh(3, 2, 1, [](Vec3 p) { return p; }), graph_with_embeddings(embed));
  }
  SECTION("rotated and translated together with the graph") {
    std::vector<Vec3> moved;
    for (const auto& p : embed) moved.push_back(rigid(p));
    check_all(box_mesh(3, 2, 1, rigid), graph_with_embeddings(moved));
  }
}

TEST_CASE("bbox-pair-k: empty graph, and a mesh that has no box", "[measuring][bbox]") {
  const auto box = box_mesh(3, 2, 1, [](Vec3 p) { return p; });
  CHECK(measure("bbox-pair-1", SkeletalGraph{}, box).empty());
  CHECK_THROWS_AS(measure("bbox-pair-2", graph_with_embeddings({{0, 0, 0}}), TriangleMesh{}), Error);
}

TEST_CASE("bbox-pair plugin descriptors are complete", "[measuring][plugins]") {
  for (const char* name : {"bbox-pair-1", "bbox-pair-2", "bbox-pair-3"}) {
    INFO(name);
    const auto* d = sfx::test::find_plugin(PluginKind::measuring, name);
    REQUIRE(d != nullptr);
    CHECK(d->version == "1.1.0");  // 1.1.0: the box searched in the principal frame
    CHECK(d->doc.find("nvarian") != std::string::npos);
    CHECK(d->params.empty());
  }
}
