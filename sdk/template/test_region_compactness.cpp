// Tests the plugin through the same interfaces sfx uses: registration, schema, factory, evaluate.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <cmath>

#include <sfx/plugin.hpp>
#include <sfx/testing.hpp>

void sfx_register_region_compactness(sfx::Registrar&);

TEST_CASE("a flat disc has compactness 1, a band less") {
  sfx::testing::CollectingRegistrar registered;
  sfx_register_region_compactness(registered);
  REQUIRE(registered.names(sfx::PluginKind::measuring) == std::vector<std::string>{"region-compactness"});
  CHECK(registered.find("region-compactness")->version == "1.0.0");
  const auto phi = registered.make<sfx::MeasuringFunction>("region-compactness");  // the schema's defaults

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
