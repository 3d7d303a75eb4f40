// generate_shape: every class gives a valid closed, connected, outward-oriented 2-manifold of
// its genus, reproducibly, with real variation between seeds and a face count near the target.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <thread>

#include <sfx/error.hpp>
#include <sfx/mesh/mesh_io.hpp>
#include <sfx/synth/synth.hpp>

#include "support/temp_dir.hpp"
#include "synth_test_support.hpp"

using namespace synth_test;

namespace {

// The genus the brief gives each class (not read from the generator).
const std::map<std::string, long> kExpectedGenus{{"biped", 0},   {"fourleg", 0}, {"cup", 1},
                                                 {"glasses", 2}, {"teddy", 0},   {"part", 2}};

void check_mesh(const sfx::TriangleMesh& mesh, const std::string& cls, std::size_t target) {
  INFO(cls << ": " << mesh.vertex_count() << " vertices, " << mesh.face_count() << " faces");
  const sfx::MeshValidation v = sfx::validate_mesh(mesh);
  INFO(v.message(mesh.source));
  REQUIRE(v.ok());
  CHECK(bad_directed_edges(mesh) == 0);
  CHECK(edge_components(mesh) == 1);
  CHECK(euler_characteristic(mesh) == 2 - 2 * kExpectedGenus.at(cls));
  CHECK(signed_volume(mesh) > 0);
  // Within a factor of 2 of the target; small targets may rise to the class's floor.
  CHECK(mesh.face_count() >= target / 2);
  CHECK(mesh.face_count() <= std::max<std::size_t>(target * 2, 3000));
}

}  // namespace

TEST_CASE("synth: the classes are the six of the brief, with their genus", "[synth]") {
  const std::vector<std::string> classes = sfx::synth_classes();
  REQUIRE(classes.size() == kExpectedGenus.size());
  for (const std::string& c : classes) {
    REQUIRE(kExpectedGenus.count(c) == 1);
    CHECK(static_cast<long>(sfx::synth_class_genus(c)) == kExpectedGenus.at(c));
  }
}

TEST_CASE("synth: every class and seed gives a valid closed manifold of the class genus", "[synth]") {
  const std::size_t target = 3000;
  for (const std::string& cls : sfx::synth_classes())
    for (std::uint64_t seed : {1u, 2u, 3u, 17u}) {
      INFO("class " << cls << ", seed " << seed);
      check_mesh(sfx::generate_shape(cls, seed, target), cls, target);
    }
}

TEST_CASE("synth: the genus survives coarse and fine meshing", "[synth]") {
  // Handles, rims and holes must stay open at the smallest allowed target and appear once at a
  // large one (no spurious tunnels from finer sampling).
  for (const std::string cls : {"cup", "glasses", "part"})
    for (std::size_t target : {std::size_t(1000), std::size_t(12000)}) {
      INFO("class " << cls << ", target " << target);
      check_mesh(sfx::generate_shape(cls, 5, target), cls, target);
    }
}

TEST_CASE("synth: the face count follows the target", "[synth]") {
  for (const std::string cls : {"biped", "teddy"}) {
    const auto small = sfx::generate_shape(cls, 4, 1500).face_count();
    const auto large = sfx::generate_shape(cls, 4, 6000).face_count();
    INFO(cls << ": " << small << " and " << large << " faces");
    // Four times the target: between 2.5 and 6.5 times the faces (each within 30% of its target).
    CHECK(static_cast<double>(large) / static_cast<double>(small) > 2.5);
    CHECK(static_cast<double>(large) / static_cast<double>(small) < 6.5);
  }
}

TEST_CASE("synth: a seed gives the same mesh and byte-identical files", "[synth]") {
  ScratchDir dir;
  for (const std::string cls : {"fourleg", "glasses"}) {
    const sfx::TriangleMesh a = sfx::generate_shape(cls, 42, 2000);
    (void)sfx::generate_shape("cup", 7, 1000);  // work in between must not leak into the next shape
    const sfx::TriangleMesh b = sfx::generate_shape(cls, 42, 2000);
    REQUIRE(a.vertices.size() == b.vertices.size());
    REQUIRE(a.triangles == b.triangles);
    CHECK(a.vertices == b.vertices);
    sfx::write_mesh(a, dir.path() + "/a.off");
    sfx::write_mesh(b, dir.path() + "/b.off");
    const std::string fa = read_file(dir.path() + "/a.off");
    CHECK(fa.size() > 1000);
    CHECK(fa == read_file(dir.path() + "/b.off"));
  }
}

TEST_CASE("synth: a shape does not depend on the thread or on work running beside it", "[synth]") {
  // sfx run generates on the calling thread, but nothing may tie the mesher to one thread's
  // state (its random sources, allocation history): two threads at once give the same meshes.
  const sfx::TriangleMesh glasses = sfx::generate_shape("glasses", 8, 2000);
  const sfx::TriangleMesh biped = sfx::generate_shape("biped", 8, 2000);
  sfx::TriangleMesh glasses_t, biped_t;
  std::thread a([&] { glasses_t = sfx::generate_shape("glasses", 8, 2000); });
  std::thread b([&] { biped_t = sfx::generate_shape("biped", 8, 2000); });
  a.join();
  b.join();
  CHECK(glasses_t.triangles == glasses.triangles);
  CHECK(glasses_t.vertices == glasses.vertices);
  CHECK(biped_t.triangles == biped.triangles);
  CHECK(biped_t.vertices == biped.vertices);
}

TEST_CASE("synth: different seeds give different shapes, not only different placements", "[synth]") {
  for (const std::string& cls : sfx::synth_classes()) {
    const sfx::TriangleMesh a = sfx::generate_shape(cls, 11, 2000);
    const sfx::TriangleMesh b = sfx::generate_shape(cls, 12, 2000);
    INFO(cls);
    CHECK(a.vertices != b.vertices);
    // Normalized principal moments do not see rotation, translation or scale.
    const auto ma = shape_moments(a), mb = shape_moments(b);
    double diff = 0;
    for (int i = 0; i < 3; ++i) diff = std::max(diff, std::abs(ma[i] - mb[i]));
    CHECK(diff > 0.005);
  }
}

TEST_CASE("synth: models are placed by a random similarity", "[synth]") {
  // The canonical shapes stand at the origin with y up; placed models are spread out, rotated
  // and scaled: their centroids and sizes differ from seed to seed.
  std::vector<double> sizes;
  std::vector<sfx::Vec3> centroids;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    sfx::TriangleMesh m = sfx::generate_shape("part", seed, 1000);
    sfx::Vec3 c;
    for (const auto& p : m.vertices) c += p;
    centroids.push_back(c / static_cast<double>(m.vertex_count()));
    sizes.push_back(std::cbrt(signed_volume(m)));
  }
  for (std::size_t i = 1; i < sizes.size(); ++i) CHECK(sfx::distance(centroids[i], centroids[0]) > 1e-3);
  const auto [lo, hi] = std::minmax_element(sizes.begin(), sizes.end());
  CHECK(*hi / *lo > 1.05);
}

TEST_CASE("synth: bad requests get specific errors", "[synth]") {
  CHECK_THAT(message_of<sfx::ConfigError>([&] { (void)sfx::generate_shape("dragon", 1, 4000); }),
             Catch::Matchers::Contains("unknown shape class 'dragon'") &&
                 Catch::Matchers::Contains("biped, fourleg, cup, glasses, teddy, part"));
  CHECK_THAT(message_of<sfx::ConfigError>([&] { (void)sfx::generate_shape("cup", 1, 10); }),
             Catch::Matchers::Contains("target_faces = 10") && Catch::Matchers::Contains("1000"));
  CHECK_THAT(message_of<sfx::ConfigError>([&] { (void)sfx::generate_shape("cup", 1, 50000000); }),
             Catch::Matchers::Contains("target_faces = 50000000"));
  CHECK_THROWS_AS(sfx::synth_class_genus("dragon"), sfx::ConfigError);
  const sfx::testing::TempDir dir("synth-root-file");
  const std::string file = dir.write("data", "not a folder");
  CHECK_THAT(message_of<sfx::ConfigError>([&] { (void)sfx::generate_dataset(file, sfx::SynthOptions{}); }),
             Catch::Matchers::Contains("is a file, not a folder"));
}
