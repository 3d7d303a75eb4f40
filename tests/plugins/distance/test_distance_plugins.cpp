// The distance plugins: registration and schemas, parameters, and behaviour on size functions
// of real meshes (SHREC 2007), where they must equal the framework functions they adapt.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include <sfx/core/registry.hpp>
#include <sfx/error.hpp>
#include <sfx/graph/skeleton.hpp>
#include <sfx/mesh/mesh_io.hpp>
#include <sfx/persistence/distances.hpp>
#include <sfx/persistence/persistence.hpp>
#include <sfx/plugin.hpp>

#include "support/builtin_plugins.hpp"

namespace {

const sfx::testing::CollectingRegistrar& builtin() { return sfx::testing::builtin_plugins(); }

std::unique_ptr<sfx::Distance> make(const std::string& name, const sfx::Params& params) {
  return std::get<sfx::DistanceFactory>(builtin().find(sfx::PluginKind::distance, name)->factory)(params);
}

std::unique_ptr<sfx::Distance> make(const std::string& name) {
  return make(name, sfx::default_params(builtin().find(name)->params));
}

// Size function of a real mesh: f = distance from the centre of the bounding sphere (rotation
// invariant), G^f with 15 levels as in the paper, φ = region area.
sfx::SizeFunction mesh_size_function(const std::string& file, double angle = 0) {
  sfx::TriangleMesh mesh = sfx::load_mesh(std::string(SFX_DATASET_DIR) + "/meshes/" + file);
  if (angle != 0) {  // rotate about an oblique axis, then re-normalize
    const double c = std::cos(angle), s = std::sin(angle);
    for (auto& v : mesh.vertices) {
      const sfx::Vec3 r{c * v.x - s * v.y, s * v.x + c * v.y, v.z};
      v = {r.x, c * r.y - s * r.z, s * r.y + c * r.z};
    }
    sfx::normalize(mesh);
  }
  sfx::ScalarField f;
  for (const auto& v : mesh.vertices) f.values.push_back(std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z));
  const sfx::SkeletalGraph graph = sfx::build_skeletal_graph(mesh, f);
  std::vector<double> phi;
  for (const auto& node : graph.nodes) phi.push_back(node.area);
  return sfx::size_function(graph, phi);
}

}  // namespace

TEST_CASE("distance plugins are registered with valid descriptors", "[plugins][distance]") {
  const std::vector<std::string> names = builtin().names(sfx::PluginKind::distance);
  for (const char* name : {"matching", "hausdorff", "wasserstein"})
    CHECK(std::count(names.begin(), names.end(), name) == 1);
  for (const std::string& name : names) {  // every distance plugin
    INFO(name);
    const auto& d = *builtin().find(sfx::PluginKind::distance, name);
    CHECK(d.kind() == sfx::PluginKind::distance);
    CHECK_NOTHROW(sfx::validate_descriptor(d, "builtin"));
    // The doc states the definition and the cornerline convention.
    CHECK(d.doc.find("cornerline") != std::string::npos);
    CHECK(d.doc.find("diagonal") != std::string::npos);
  }
  const auto& params = builtin().find("wasserstein")->params;
  REQUIRE(params.size() == 2);
  CHECK(params[0].name == "p");
  CHECK(params[1].name == "internal_p");
  CHECK(builtin().find("matching")->params.empty());
}

TEST_CASE("distance plugins on size functions of real meshes", "[plugins][distance][dataset]") {
  const sfx::SizeFunction human1 = mesh_size_function("1.off.gz");
  const sfx::SizeFunction human1_rotated = mesh_size_function("1.off.gz", 0.7);
  const sfx::SizeFunction human2 = mesh_size_function("2.off.gz");
  const sfx::SizeFunction airplane = mesh_size_function("61.off.gz");
  REQUIRE(!human1.cornerpoints.empty());
  REQUIRE(sfx::cornerline_count(human1) == 1);  // a connected surface gives a connected graph

  const auto matching = make("matching");
  const auto hausdorff = make("hausdorff");
  const auto wasserstein = make("wasserstein");
  const std::vector<const sfx::SizeFunction*> all{&human1, &human1_rotated, &human2, &airplane};
  for (const auto* a : all)
    for (const auto* b : all) {
      // Thin adapters: exactly the framework's values.
      REQUIRE(matching->evaluate(*a, *b) == sfx::matching_distance(*a, *b));
      REQUIRE(hausdorff->evaluate(*a, *b) == sfx::hausdorff_distance(*a, *b));
      REQUIRE(wasserstein->evaluate(*a, *b) == sfx::wasserstein_distance(*a, *b, 1.0));
      REQUIRE(hausdorff->evaluate(*a, *b) <= matching->evaluate(*a, *b));
      REQUIRE(matching->evaluate(*a, *b) <= wasserstein->evaluate(*a, *b) + 1e-15);
    }
  // f and φ are rotation invariant: the rotated copy is (up to rounding) the same size function.
  const double self = matching->evaluate(human1, human1_rotated);
  const double other = matching->evaluate(human1, airplane);
  CHECK(self < 1e-6 * other);
  CHECK(matching->evaluate(human1, human1) == 0);
  CHECK(other > 0);
}

TEST_CASE("wasserstein plugin parameters", "[plugins][distance]") {
  sfx::SizeFunction a, b;
  a.cornerpoints = {{0, 2, 2}};
  b.cornerpoints = {{0, 2.5, 1}};
  sfx::Params params = sfx::default_params(builtin().find("wasserstein")->params);
  CHECK(make("wasserstein", params)->evaluate(a, b) == 1.5);
  params.set("p", 2.0);
  CHECK(make("wasserstein", params)->evaluate(a, b) == Approx(std::sqrt(1.25)).epsilon(1e-15));
  params.set("p", 1.0);
  params.set("internal_p", 2.0);
  CHECK(make("wasserstein", params)->evaluate(a, b) == Approx(0.5 + std::sqrt(2.0)).epsilon(1e-15));
  params.set("internal_p", 0.5);
  CHECK_THROWS_AS(make("wasserstein", params), sfx::ConfigError);
}
