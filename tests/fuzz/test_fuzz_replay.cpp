// The fuzz targets' entry points in the normal test suite: every seed (corpus/<target>/) and
// every input a fuzzer once broke sfx with (regressions/<target>/, each fixed) runs through the
// same code as under libFuzzer. A crash, a sanitizer report (scripts/sanitize.sh), an abort of a
// round-trip check or an exception that is not an sfx::Error fails the test.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <boost/filesystem.hpp>

#include <sfx/error.hpp>
#include <sfx/mesh/mesh_io.hpp>

extern "C" int sfx_fuzz_mesh_entry(const std::uint8_t* data, std::size_t size);
extern "C" int sfx_fuzz_diagram_entry(const std::uint8_t* data, std::size_t size);
extern "C" int sfx_fuzz_experiment_entry(const std::uint8_t* data, std::size_t size);

namespace fs = boost::filesystem;

namespace {

using Entry = int (*)(const std::uint8_t*, std::size_t);

std::string slurp(const fs::path& p) {
  std::ifstream in(p.string(), std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Files of tests/fuzz/<folder>/<target>/, sorted (deterministic order).
std::vector<fs::path> inputs(const std::string& folder, const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(SFX_FUZZ_DIR) / folder / target;
  if (fs::is_directory(dir))
    for (fs::directory_iterator it(dir), end; it != end; ++it)
      if (fs::is_regular_file(it->path())) files.push_back(it->path());
  std::sort(files.begin(), files.end());
  return files;
}

std::size_t replay(const std::string& target, Entry entry) {
  std::size_t n = 0;
  for (const char* folder : {"corpus", "regressions"})
    for (const fs::path& file : inputs(folder, target)) {
      INFO(file.string());
      const std::string bytes = slurp(file);
      CHECK(entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()) == 0);
      ++n;
    }
  return n;
}

}  // namespace

TEST_CASE("fuzz_mesh seeds and regressions replay cleanly", "[fuzz]") {
  CHECK(replay("fuzz_mesh", &sfx_fuzz_mesh_entry) >= 10);
}

TEST_CASE("fuzz_diagram seeds and regressions replay cleanly", "[fuzz]") {
  CHECK(replay("fuzz_diagram", &sfx_fuzz_diagram_entry) >= 4);
}

TEST_CASE("fuzz_experiment seeds and regressions replay cleanly", "[fuzz]") {
  CHECK(replay("fuzz_experiment", &sfx_fuzz_experiment_entry) >= 5);
}

// ---- Regressions found while fuzzing, each with the behaviour it must keep ----

namespace {

std::string tetra_off(double s, bool inward = false) {
  std::ostringstream off;
  off.precision(17);
  off << "OFF\n4 4 0\n0 0 0\n" << s << " 0 0\n0 " << s << " 0\n0 0 " << s << "\n";
  off << (inward ? "3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n" : "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  return off.str();
}

}  // namespace

TEST_CASE("meshes far from unit scale are validated, oriented and normalized as at unit scale", "[fuzz][mesh]") {
  // Areas and squared lengths overflowed (1e155) or underflowed (1e-160): a regular tetrahedron
  // was refused as "4 faces have zero area", and normalize() would have collapsed it to a point.
  const sfx::TriangleMesh unit = sfx::build_mesh(sfx::read_polygon_soup_from_memory(tetra_off(1), "off", "unit"));
  for (double s : {1e155, 1e300, 1e-160, 1e-300}) {
    for (bool inward : {false, true}) {
      INFO("scale " << s << (inward ? ", faces inward" : ""));
      const auto soup = sfx::read_polygon_soup_from_memory(tetra_off(s, inward), "off", "scaled");
      CHECK(sfx::validate_mesh(soup).ok());
      const sfx::TriangleMesh m = sfx::build_mesh(soup);
      REQUIRE(m.vertex_count() == 4);
      for (std::size_t v = 0; v < 4; ++v) {
        CHECK(m.vertices[v].x == Approx(unit.vertices[v].x).margin(1e-12));
        CHECK(m.vertices[v].y == Approx(unit.vertices[v].y).margin(1e-12));
        CHECK(m.vertices[v].z == Approx(unit.vertices[v].z).margin(1e-12));
      }
      // Outward orientation: the same triangles as the unit tetrahedron's (inward ones flipped).
      CHECK(m.triangles == unit.triangles);
      CHECK(m.normalization.scale == Approx(unit.normalization.scale / s));
    }
  }
  // The same mesh with build_mesh(normalize = false) keeps its coordinates bit for bit.
  sfx::MeshLoadOptions keep;
  keep.normalize = false;
  const sfx::TriangleMesh raw =
      sfx::build_mesh(sfx::read_polygon_soup_from_memory(tetra_off(1e300), "off", "raw"), keep);
  CHECK(raw.vertices[1].x == 1e300);
  // Beyond double range (the scale to the unit sphere would be infinite): a clear error.
  try {
    sfx::build_mesh(sfx::read_polygon_soup_from_memory(tetra_off(1e-320), "off", "tiny.off"));
    FAIL("a mesh of size 1e-320 was accepted");
  } catch (const sfx::MeshError& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("tiny.off: cannot normalize") &&
                             Catch::Matchers::Contains("rescale the model"));
  }
}
