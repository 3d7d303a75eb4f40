// Tests the plugin through the same interfaces sfx uses: registration, schema, factory, evaluate.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <cmath>

#include <sfx/plugin.hpp>

void sfx_register_region_compactness(sfx::Registrar&);

namespace {
struct Collect final : sfx::Registrar {
  std::vector<sfx::PluginDescriptor> plugins;
  void add(sfx::PluginDescriptor d) override { plugins.push_back(std::move(d)); }
};
}  // namespace

TEST_CASE("a flat disc has compactness 1, a band less") {
  Collect c;
  sfx_register_region_compactness(c);
  REQUIRE(c.plugins.size() == 1);
  const auto& d = c.plugins[0];
  REQUIRE(d.kind() == sfx::PluginKind::measuring);
  auto phi = std::get<sfx::MeasuringFactory>(d.factory)(sfx::default_params(d.params));

  // Two regions of a hand-made graph: a unit disc (boundary 2π) and a 10×0.1 band (boundary 2×10).
  sfx::SkeletalGraph g;
  g.nodes.resize(2);
  g.nodes[0].area = M_PI;
  g.nodes[1].area = 1.0;
  sfx::BoundaryComponent circle;
  circle.lower = 0;
  circle.upper = 1;
  circle.length = 2 * M_PI;
  sfx::BoundaryComponent far = circle;
  far.length = 20 - 2 * M_PI;
  g.arcs = {circle, far};
  g.nodes[0].boundary = {0};
  g.nodes[1].boundary = {0, 1};
  sfx::TriangleMesh mesh;
  sfx::ScalarField f;
  auto values = phi->evaluate({mesh, f, g});
  REQUIRE(values.size() == 2);
  CHECK(values[0] == Approx(1.0));
  CHECK(values[1] == Approx(4 * M_PI / 400.0));
}
