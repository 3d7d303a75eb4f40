// The descriptor plugins d2 (Osada et al. 2002) and spherical-harmonics (Kazhdan et al. 2003) on
// analytic shapes: the sphere's known chord-length density, invariance under similarities,
// discrimination, determinism (also under concurrent calls), schemas and error handling.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <tbb/parallel_for.h>

#include <sfx/core/registry.hpp>
#include <sfx/error.hpp>
#include <support/shapes.hpp>

#include "descriptor_support.hpp"

using sfx::testing::describe;
using sfx::testing::make_descriptor;

namespace {

const double kPi = 3.14159265358979323846;

// The shapes both descriptors are held to: a sphere, capsules, a torus and a star.
const sfx::TriangleMesh& sphere() {
  static const sfx::TriangleMesh m = sfx::testing::icosphere(4);
  return m;
}
const sfx::TriangleMesh& capsule() {
  static const sfx::TriangleMesh m = sfx::testing::capsule(0.5, 1.5);
  return m;
}
const sfx::TriangleMesh& torus() {
  static const sfx::TriangleMesh m = sfx::testing::torus(1.0, 0.35);
  return m;
}
const sfx::TriangleMesh& star() {
  static const sfx::TriangleMesh m = sfx::testing::star(5, 0.05);
  return m;
}

// The same surface with its triangles in reverse order, each rotated to start at its second corner.
sfx::TriangleMesh reordered(sfx::TriangleMesh mesh) {
  std::reverse(mesh.triangles.begin(), mesh.triangles.end());
  for (auto& t : mesh.triangles) t = {t[1], t[2], t[0]};
  return mesh;
}

double band_energy_fraction(const std::vector<double>& feature, int shells, int bands, int band) {
  double part = 0, total = 0;
  for (int k = 0; k < shells; ++k)
    for (int l = 0; l < bands; ++l) {
      const double e = feature[k * bands + l] * feature[k * bands + l];
      total += e;
      if (l == band) part += e;
    }
  return part / total;
}

}  // namespace

TEST_CASE("descriptor plugins are registered with valid descriptors", "[plugins][descriptor]") {
  for (const char* name : {"d2", "spherical-harmonics"}) {
    INFO(name);
    const sfx::PluginDescriptor& d = sfx::testing::builtin_plugin(name);
    CHECK(d.kind() == sfx::PluginKind::descriptor);
    CHECK_NOTHROW(sfx::validate_descriptor(d, "builtin"));
    for (const char* word : {"Invariances", "rotation", "translation", "scale"})
      CHECK(d.doc.find(word) != std::string::npos);
  }
  CHECK(sfx::testing::builtin_plugin("d2").doc.find("Osada") != std::string::npos);
  CHECK(sfx::testing::builtin_plugin("spherical-harmonics").doc.find("Kazhdan") != std::string::npos);
  CHECK(sfx::testing::builtin_plugin("spherical-harmonics").doc.find("2003") != std::string::npos);
  const sfx::Params d2 = sfx::testing::descriptor_params("d2");
  CHECK(d2.get_int("pairs") == 200000);
  CHECK(d2.get_int("bins") == 64);
  CHECK(d2.get_real("range") == 4.0);
  CHECK(d2.get_string("distance") == "l1");
  const sfx::Params sh = sfx::testing::descriptor_params("spherical-harmonics");
  CHECK(sh.get_int("grid") == 64);
  CHECK(sh.get_int("shells") == 32);
  CHECK(sh.get_int("bands") == 16);
}

TEST_CASE("the schemas refuse bad parameters", "[plugins][descriptor]") {
  using Raw = std::map<std::string, std::string>;
  for (const Raw& raw : {Raw{{"bins", "0"}}, Raw{{"bins", "1"}}, Raw{{"pairs", "0"}}, Raw{{"pairs", "-5"}},
                         Raw{{"pairs", "20000000"}}, Raw{{"range", "0"}}, Raw{{"seed", "-1"}},
                         Raw{{"distance", "cosine"}}, Raw{{"bins", "8.5"}}, Raw{{"unknown", "1"}}}) {
    INFO(raw.begin()->first << " = " << raw.begin()->second);
    CHECK_THROWS_AS(sfx::testing::descriptor_params("d2", raw), sfx::ConfigError);
  }
  for (const Raw& raw : {Raw{{"grid", "0"}}, Raw{{"grid", "4"}}, Raw{{"grid", "1000"}}, Raw{{"shells", "0"}},
                         Raw{{"bands", "0"}}, Raw{{"bands", "65"}}, Raw{{"width", "0"}}}) {
    INFO(raw.begin()->first << " = " << raw.begin()->second);
    CHECK_THROWS_AS(sfx::testing::descriptor_params("spherical-harmonics", raw), sfx::ConfigError);
  }
  CHECK_NOTHROW(sfx::testing::descriptor_params("d2", {{"bins", "2"}, {"distance", "emd1"}, {"range", "3"}}));
}

TEST_CASE("d2 of the unit sphere follows the density of its chord lengths", "[plugins][descriptor][d2]") {
  // Chord lengths r between uniform points on the unit sphere have density r/2 on [0, 2] (mean
  // 4/3), so s = r / (4/3) has density 8s/9 on [0, 1.5]: bin [s0, s1] holds 4/9 (s1^2 - s0^2).
  const sfx::TriangleMesh mesh = sfx::testing::icosphere(5);  // 20480 faces
  const auto d2 = make_descriptor("d2");
  const std::vector<double> h = describe(*d2, mesh);
  REQUIRE(h.size() == 64);
  const double n = 200000, width = 4.0 / 64;
  double l1 = 0, total = 0;
  for (int i = 0; i < 64; ++i) {
    const double s0 = std::min(1.5, i * width), s1 = std::min(1.5, (i + 1) * width);
    const double expected = 4.0 / 9 * (s1 * s1 - s0 * s0);
    INFO("bin " << i << ": " << h[i] << " expected " << expected);
    // Five standard deviations of the bin's binomial count, plus the tessellation's own deviation.
    CHECK(std::abs(h[i] - expected) <= 5 * std::sqrt(expected / n) + 1e-3);
    if (i >= 25) CHECK(h[i] == 0);
    l1 += std::abs(h[i] - expected);
    total += h[i];
  }
  CHECK(total == Approx(1).epsilon(1e-12));
  CHECK(l1 < 0.02);
  // Another seed is another sample of the same distribution, not the same sample.
  const std::vector<double> other = describe(*make_descriptor("d2", {{"seed", "7"}}), mesh);
  CHECK(other != h);
  CHECK(d2->distance(h, other) < 0.03);
}

TEST_CASE("d2 distances between histograms", "[plugins][descriptor][d2]") {
  std::vector<double> a(64, 0.0), b(64, 0.0), c(64, 0.0);
  a[0] = 1;
  b[1] = 1;
  c[0] = c[3] = 0.5;
  const auto at = [&](const char* name) { return make_descriptor("d2", {{"distance", name}}); };
  CHECK(at("l1")->distance(a, b) == 2);
  CHECK(at("l2")->distance(a, b) == Approx(std::sqrt(2.0)));
  CHECK(at("chi2")->distance(a, b) == 2);
  CHECK(at("chi2")->distance(a, c) == Approx(0.25 / 1.5 + 0.25 / 0.5));
  // Earth mover's: moving all mass one bin (4/64 mean distances) costs 1/16; half of it three bins, 3/32.
  CHECK(at("emd1")->distance(a, b) == Approx(1.0 / 16));
  CHECK(at("emd1")->distance(a, c) == Approx(3.0 / 32));
  for (const char* name : {"l1", "l2", "chi2", "emd1"}) {
    INFO(name);
    const auto d = at(name);
    CHECK(d->distance(a, a) == 0);
    CHECK(d->distance(a, c) == d->distance(c, a));
    CHECK(d->distance(b, c) == d->distance(c, b));
  }
}

TEST_CASE("descriptors are invariant under similarities and tell shapes apart", "[plugins][descriptor]") {
  struct Case {
    const char* name;
    double tolerance;  // self distance / (sphere-capsule distance) allowed
  };
  // The copy's triangles are also listed in another order (and each starts at another corner),
  // so d2 draws other points: its distance is the sampling error (about 0.01). The voxel grid of
  // spherical-harmonics is fixed in space, so its invariance is up to the grid's resolution.
  for (const Case& c : {Case{"d2", 0.05}, Case{"spherical-harmonics", 0.02}}) {
    INFO(c.name);
    const auto descriptor = make_descriptor(c.name);
    const double reference = descriptor->distance(describe(*descriptor, sphere()), describe(*descriptor, capsule()));
    CHECK(reference > 0);
    const std::vector<const sfx::TriangleMesh*> shapes{&sphere(), &capsule(), &torus(), &star()};
    for (std::size_t s = 0; s < shapes.size(); ++s) {
      const std::vector<double> original = describe(*descriptor, *shapes[s]);
      for (std::uint64_t seed : {1, 2, 3}) {
        const sfx::testing::Similarity t = sfx::testing::random_similarity(seed + 10 * s);
        const sfx::TriangleMesh copy = reordered(sfx::testing::transformed(*shapes[s], t));
        const double self = descriptor->distance(original, describe(*descriptor, copy));
        INFO("shape " << s << " seed " << seed << ": " << self << " vs " << reference);
        CHECK(self < c.tolerance * reference);
      }
      // ... and every other shape is far from it.
      for (std::size_t o = 0; o < shapes.size(); ++o)
        if (o != s) {
          const double other = descriptor->distance(original, describe(*descriptor, *shapes[o]));
          INFO("shapes " << s << ", " << o << ": " << other << " vs " << reference);
          CHECK(other > 0.25 * reference);
        }
    }
  }
}

TEST_CASE("d2 does not depend on the tessellation beyond sampling error", "[plugins][descriptor][d2]") {
  const auto d2 = make_descriptor("d2");
  const double retessellated = d2->distance(describe(*d2, sphere()), describe(*d2, sfx::testing::uv_sphere(96, 48)));
  const double different = d2->distance(describe(*d2, sphere()), describe(*d2, capsule()));
  INFO(retessellated << " vs " << different);
  CHECK(retessellated < 0.1 * different);
}

TEST_CASE("spherical-harmonics of a sphere is all in band 0", "[plugins][descriptor][spherical-harmonics]") {
  const auto sh = make_descriptor("spherical-harmonics");
  const std::vector<double> f = describe(*sh, sfx::testing::icosphere(5, 3.0));
  REQUIRE(f.size() == 32 * 16);
  CHECK(band_energy_fraction(f, 32, 16, 0) > 0.999);
  // RMS radius 1 puts the surface on shell 16 of 32 (radius 2 * 16/32), where the indicator is
  // about 1: its band-0 norm is about sqrt(4 pi); shells far from the surface see nothing.
  CHECK(f[15 * 16] > 0.85 * std::sqrt(4 * kPi));
  CHECK(f[15 * 16] <= std::sqrt(4 * kPi) * (1 + 1e-9));
  CHECK(f[5 * 16] == 0);
  CHECK(f[31 * 16] == 0);
  // A capsule is not a sphere: its axis puts energy in the even bands.
  const std::vector<double> g = describe(*sh, capsule());
  CHECK(band_energy_fraction(g, 32, 16, 0) < 0.9);
  CHECK(band_energy_fraction(g, 32, 16, 2) > 0.03);
  CHECK(band_energy_fraction(g, 32, 16, 1) < 0.01);  // symmetric under z -> -z: odd bands vanish
}

TEST_CASE("descriptor evaluations are deterministic, also concurrently", "[plugins][descriptor]") {
  for (const char* name : {"d2", "spherical-harmonics"}) {
    INFO(name);
    const auto descriptor = make_descriptor(name);
    const std::vector<const sfx::TriangleMesh*> shapes{&sphere(), &capsule(), &torus(), &star()};
    std::vector<std::vector<double>> sequential;
    for (const auto* mesh : shapes) sequential.push_back(describe(*descriptor, *mesh));
    CHECK(describe(*descriptor, star()) == sequential[3]);
    // A second instance with the same parameters gives the same values.
    CHECK(describe(*make_descriptor(name), torus()) == sequential[2]);
    std::vector<std::vector<double>> concurrent(12);
    tbb::parallel_for(std::size_t(0), concurrent.size(),
                      [&](std::size_t i) { concurrent[i] = describe(*descriptor, *shapes[i % shapes.size()]); });
    for (std::size_t i = 0; i < concurrent.size(); ++i) CHECK(concurrent[i] == sequential[i % shapes.size()]);
    std::vector<double> distances(16);
    tbb::parallel_for(std::size_t(0), distances.size(), [&](std::size_t i) {
      distances[i] = descriptor->distance(sequential[i / 4], sequential[i % 4]);
    });
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t j = 0; j < 4; ++j) {
        CHECK(distances[i * 4 + j] == descriptor->distance(sequential[i], sequential[j]));
        CHECK(distances[i * 4 + j] == distances[j * 4 + i]);
        CHECK((distances[i * 4 + j] == 0) == (i == j));
      }
  }
}

TEST_CASE("descriptor errors are PluginErrors", "[plugins][descriptor]") {
  const auto d2 = make_descriptor("d2");
  const auto sh = make_descriptor("spherical-harmonics", {{"shells", "4"}, {"bands", "3"}});
  // Mismatched lengths (another configuration's output, or garbage) are refused, never read past.
  const std::vector<double> h64(64, 1.0 / 64), h32(32, 1.0 / 32);
  CHECK_THROWS_AS(d2->distance(h64, h32), sfx::PluginError);
  CHECK_THROWS_AS(d2->distance(h32, h32), sfx::PluginError);
  CHECK_THROWS_AS(d2->distance({}, h64), sfx::PluginError);
  CHECK_NOTHROW(d2->distance(h64, h64));
  const std::vector<double> f12(12, 1.0), f13(13, 1.0);
  CHECK_THROWS_AS(sh->distance(f12, f13), sfx::PluginError);
  CHECK_THROWS_AS(sh->distance(f13, f13), sfx::PluginError);
  CHECK(sh->distance(f12, f12) == 0);
  CHECK_THROWS_WITH(d2->distance(h64, h32), Catch::Contains("64") && Catch::Contains("32"));
  // A mesh without area cannot be described.
  sfx::TriangleMesh empty;
  empty.source = "empty.off";
  CHECK_THROWS_AS(describe(*d2, empty), sfx::PluginError);
  CHECK_THROWS_AS(describe(*sh, empty), sfx::PluginError);
  sfx::TriangleMesh flat;
  flat.source = "flat.off";
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  CHECK_THROWS_WITH(describe(*d2, flat), Catch::Contains("flat.off"));
  CHECK_THROWS_AS(describe(*sh, flat), sfx::PluginError);
}
