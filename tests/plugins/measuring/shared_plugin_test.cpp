// The measuring plugins built as shared libraries load through the registry and compute the same
// values as the statically linked ones.
#include <catch2/catch.hpp>

#include <sfx/core/registry.hpp>

#include "measuring_support.hpp"

using namespace sfx;

namespace {

// Three regions in a chain: a minimum, a middle region with one contour each way, a maximum.
SkeletalGraph chain_graph() {
  SkeletalGraph g;
  g.levels = {0.3, 0.6};
  for (int i = 0; i < 2; ++i) {
    BoundaryComponent a;
    a.level = std::size_t(i);
    a.lower = NodeId(i);
    a.upper = NodeId(i + 1);
    const double z = i;
    a.polyline = {{1, 0, z}, {0, 2, z}, {-1, 0, z}, {0, -2, z}};
    a.length = 4 * std::sqrt(5.0);
    a.barycenter = {0, 0, z};
    g.arcs.push_back(a);
  }
  for (int i = 0; i < 3; ++i) {
    Region r;
    r.interval = std::size_t(i);
    r.area = 1.5 + i;
    r.barycenter = {0.1 * i, 0, i - 0.5};
    r.f_mean = 0.3 * i + 0.1;
    r.vertices = {{1, 0, i - 1.0}, {0, 2, i + 0.0}, {0, 0, i - 2.0}};
    if (i > 0) r.boundary.push_back(ArcId(i - 1));
    if (i < 2) r.boundary.push_back(ArcId(i));
    g.nodes.push_back(r);
  }
  return g;
}

}  // namespace

TEST_CASE("shared measuring plugins load and agree with the static ones", "[measuring][plugins]") {
  const std::vector<std::string>& names = sfx::test::all_measures();
  REQUIRE_FALSE(names.empty());
  const auto g = chain_graph();
  TriangleMesh mesh;  // only its vertices matter (bounding box)
  mesh.vertices = {{-1, -2, -2}, {1, -2, -2}, {-1, 2, -2}, {-1, -2, 2}, {1, 2, 2}, {1, 2, -2}};
  const ScalarField f;
  PluginRegistry registry;
  for (const auto& name : names) {
    INFO(name);
    const std::string path = std::string(SFX_PLUGIN_BUILD_DIR) + "/" + name + ".so";
    registry.load_library(path);
    const auto& plugin = registry.get(PluginKind::measuring, name);
    CHECK(plugin.library_path == path);
    const auto shared = make_measuring(plugin, default_params(plugin.descriptor.params));
    const auto from_shared = shared->evaluate({mesh, f, g});
    const auto from_static = sfx::test::measure(name, g, mesh, f);
    CHECK(from_shared == from_static);
    REQUIRE(from_shared.size() == 3);
  }
}
