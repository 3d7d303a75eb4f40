// The descriptor plugins on real meshes (SHREC 2007 Watertight, loaded and normalised as the
// pipeline does): a rotated copy is near, models of other classes are far.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include <sfx/mesh/mesh_io.hpp>

#include "descriptor_support.hpp"

namespace {

sfx::TriangleMesh shrec(const std::string& file, double angle = 0) {
  sfx::TriangleMesh mesh = sfx::load_mesh(std::string(SFX_DATASET_DIR) + "/meshes/" + file);
  if (angle != 0) {  // rotate about an oblique axis, then re-normalise as the pipeline would
    const double c = std::cos(angle), s = std::sin(angle);
    for (auto& v : mesh.vertices) {
      const sfx::Vec3 r{c * v.x - s * v.y, s * v.x + c * v.y, v.z};
      v = {r.x, c * r.y - s * r.z, s * r.y + c * r.z};
    }
    sfx::normalize(mesh);
  }
  return mesh;
}

}  // namespace

TEST_CASE("descriptor plugins on SHREC 2007 meshes", "[plugins][descriptor][dataset]") {
  const sfx::TriangleMesh human = shrec("1.off.gz"), human_rotated = shrec("1.off.gz", 0.7),
                          airplane = shrec("61.off.gz"), cup = shrec("21.off.gz");
  for (const char* name : {"d2", "spherical-harmonics"}) {
    INFO(name);
    const auto descriptor = sfx::testing::make_descriptor(name);
    const auto a = sfx::testing::describe(*descriptor, human);
    const auto b = sfx::testing::describe(*descriptor, human_rotated);
    const auto c = sfx::testing::describe(*descriptor, airplane);
    const auto d = sfx::testing::describe(*descriptor, cup);
    for (const auto& v : {a, b, c, d})
      for (double x : v) REQUIRE(std::isfinite(x));
    const double self = descriptor->distance(a, b);
    const double far = std::min(descriptor->distance(a, c), descriptor->distance(a, d));
    INFO(self << " vs " << far);
    CHECK(self < 0.25 * far);
    CHECK(descriptor->distance(a, c) == descriptor->distance(c, a));
  }
}
