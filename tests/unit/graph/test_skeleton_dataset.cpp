// G^f on the 400 real meshes of SHREC 2007 Watertight: with f = distance from the area-weighted
// barycenter and 15 levels, the graph must have as many independent cycles as the surface has
// handles (stats.csv gives the genus).
#include <catch2/catch.hpp>

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>

#include <sfx/error.hpp>
#include <sfx/geodesic/features.hpp>
#include <sfx/graph/skeleton.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "support/shapes.hpp"

using namespace sfx;

namespace {
struct Entry {
  std::string file;
  int genus = 0;
};

std::vector<Entry> read_stats() {
  const std::string path = std::string(SFX_DATASET_DIR) + "/stats.csv";
  std::ifstream in(path);
  REQUIRE(in);
  std::string line;
  std::getline(in, line);
  REQUIRE(line.rfind("file,class,vertices,faces,edges,components,euler_characteristic,genus", 0) == 0);
  std::vector<Entry> entries;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    REQUIRE(cells.size() >= 8);
    entries.push_back({cells[0], std::stoi(cells[7])});
  }
  return entries;
}
}  // namespace

TEST_CASE("skeletal graph cycles equal the genus on SHREC 2007 watertight", "[skeleton][dataset]") {
  const auto entries = read_stats();
  REQUIRE(entries.size() == 400);
  std::size_t matched = 0, refined = 0, handles = 0, unvalidated = 0;
  std::ostringstream notes;
  double seconds = 0;
  std::ostringstream failures;
  for (const auto& entry : entries) {
    const auto path = std::string(SFX_DATASET_DIR) + "/" + entry.file;
    TriangleMesh mesh;
    try {
      mesh = load_mesh(path);
    } catch (const MeshError& e) {
      // A few meshes have zero-area faces, which the loader refuses; the combinatorial
      // construction does not need positive areas, so build those from the raw faces.
      mesh = triangulate(read_polygon_soup(path));
      normalize(mesh);
      ++unvalidated;
      notes << "  " << entry.file << " read without validation: " << std::string(e.what()).substr(0, 120) << "\n";
    }
    const auto f = testing::distance_field(mesh, testing::area_barycenter(mesh));
    const auto start = std::chrono::steady_clock::now();
    const auto g = build_skeletal_graph(mesh, f);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    INFO(entry.file);
    // Exact facts whatever the outcome of refinement.
    int chi = 0, missing = 0;
    for (const auto& r : g.nodes) chi += r.euler_characteristic, missing += r.genus;
    CHECK(chi == 2 - 2 * entry.genus);
    CHECK(int(independent_cycles(g)) + missing == entry.genus);
    CHECK(connected_components(g) == 1);
    refined += g.refinement_rounds > 0;
    handles += entry.genus > 0;
    if (int(independent_cycles(g)) == entry.genus) {
      ++matched;
    } else {
      failures << "  " << entry.file << ": genus " << entry.genus << ", " << independent_cycles(g) << " cycles, "
               << g.refinement_rounds << " refinement rounds; "
               << (g.warnings.empty() ? std::string("no warning") : g.warnings.front()) << "\n";
    }
  }
  std::cout << "skeletal graph on SHREC07 watertight: cycles == genus for " << matched << " / " << entries.size()
            << " meshes (" << handles << " with handles, " << refined << " needed refinement, " << unvalidated
            << " loaded without validation); build time " << seconds << " s total\n"
            << failures.str() << notes.str();
  CHECK(matched * 100 >= entries.size() * 99);
}

TEST_CASE("the default refinement resolves a handle that needs nine rounds (SHREC 5, f4, 3 levels)",
          "[skeleton][dataset]") {
  // With 8 rounds (the former default) the region f4 in (-1.13634, -1.13495) kept its handle and
  // G^f had no cycle for this genus-1 mesh.
  const TriangleMesh mesh = load_mesh(std::string(SFX_DATASET_DIR) + "/meshes/5.off.gz");
  const ScalarField f = curvature_geodesic_distance(mesh, 0.3, 0.3, GeodesicMethod::heat);
  SkeletonSettings s;
  s.levels = 3;
  const auto g = build_skeletal_graph(mesh, f, s);
  CHECK(independent_cycles(g) == 1);
  CHECK(g.refinement_rounds > 8);
  CHECK(g.warnings.empty());
}
