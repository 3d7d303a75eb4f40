// All four mapping functions on every mesh of the SHREC 2007 watertight dataset (label: dataset).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <map>

#include <sfx/geodesic/geodesic.hpp>
#include <sfx/graph/skeleton.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "mapping_support.hpp"

using namespace sfx;

namespace {

std::vector<std::string> meshes_of_class(const std::string& cls) {
  std::ifstream in(std::string(SFX_DATASET_DIR) + "/classes.csv");
  REQUIRE(in.good());
  std::string line;
  std::getline(in, line);
  std::vector<std::string> files;
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    if (comma != std::string::npos && line.substr(comma + 1) == cls) files.push_back(line.substr(0, comma));
  }
  return files;
}

// stats.csv: file -> genus.
std::map<std::string, int> genus_by_file() {
  std::ifstream in(std::string(SFX_DATASET_DIR) + "/stats.csv");
  std::string line;
  std::getline(in, line);
  std::map<std::string, int> out;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::size_t start = 0;
    for (std::size_t c = line.find(',');; c = line.find(',', start)) {
      cols.push_back(line.substr(start, c == std::string::npos ? std::string::npos : c - start));
      if (c == std::string::npos) break;
      start = c + 1;
    }
    if (cols.size() > 7) out[cols[0]] = std::stoi(cols[7]);
  }
  return out;
}

void check_class(const std::string& cls) {
  static const std::map<std::string, int> genus = genus_by_file();
  const std::vector<std::string> files = meshes_of_class(cls);
  REQUIRE(files.size() == 20);
  const char* names[] = {"barycenter-distance", "bounding-sphere-distance", "integral-geodesic", "curvature-geodesic"};
  std::vector<std::unique_ptr<MappingFunction>> maps;
  for (const char* n : names) maps.push_back(sfx::testing::make_builtin_mapping(n));
  for (const std::string& file : files) {
    const TriangleMesh mesh = load_mesh(std::string(SFX_DATASET_DIR) + "/" + file);
    for (std::size_t m = 0; m < maps.size(); ++m) {
      INFO(file << ", " << names[m]);
      const ScalarField f = maps[m]->evaluate(mesh);
      REQUIRE(f.size() == mesh.vertex_count());
      REQUIRE(std::all_of(f.values.begin(), f.values.end(), [](double x) { return std::isfinite(x); }));
      const auto [lo, hi] = std::minmax_element(f.values.begin(), f.values.end());
      // Topological consistency (paper §4.1): G^f has as many independent cycles as M has
      // handles, with 15 levels and refinement, for every mapping function.
      REQUIRE(genus.count(file));
      const SkeletalGraph graph = build_skeletal_graph(mesh, f);
      CHECK(independent_cycles(graph) == static_cast<std::size_t>(genus.at(file)));
      switch (m) {
        case 0:  // distances inside the unit sphere, not all equal
          CHECK(*lo >= 0);
          CHECK(*hi <= 2 + 1e-9);
          CHECK(*hi > *lo);
          break;
        case 1:  // the mesh was normalized into its minimal enclosing sphere: max f2 = 1
          CHECK(*hi == Approx(1.0).margin(1e-9));
          break;
        case 2:
          CHECK(*lo == 0.0);
          CHECK(*hi == 1.0);
          break;
        case 3: {  // 0 exactly at the feature points, negative elsewhere
          CHECK(*hi == 0.0);
          CHECK(*lo < 0);
          // -f4 = g(., tips) lies between two rigorous bounds of the geodesic distance: the
          // Euclidean distance and the edge-path (Dijkstra) distance to the nearest tip. On these
          // meshes the heat method's mean is 0.88..1.00 of the Dijkstra mean (measured; Dijkstra
          // runs 3-8% long), so a mean below 0.85 means the field is wrong somewhere large.
          std::vector<VertexId> tips;
          for (std::size_t v = 0; v < f.size(); ++v)
            if (f[v] == 0.0) tips.push_back(static_cast<VertexId>(v));
          REQUIRE_FALSE(tips.empty());
          const std::vector<double> d = MeshGeodesicSolver(mesh, GeodesicMethod::dijkstra).distances_from(tips);
          std::size_t above = 0, below = 0;
          double sum_f = 0, sum_d = 0;
          for (std::size_t v = 0; v < f.size(); ++v) {
            double euclidean = 1e300;
            for (VertexId t : tips) euclidean = std::min(euclidean, distance(mesh.vertices[v], mesh.vertices[t]));
            above += -f[v] > d[v] * (1 + 1e-12);
            below += -f[v] < euclidean * (1 - 1e-12);
            sum_f += -f[v];
            sum_d += d[v];
          }
          CHECK(above == 0);
          CHECK(below == 0);
          CHECK(sum_f / sum_d > 0.85);
          CHECK(sum_f / sum_d <= 1.0);
          break;
        }
      }
    }
  }
}

}  // namespace

#define SFX_MAPPING_DATASET_CLASS(cls) \
  TEST_CASE("mapping functions on every SHREC 2007 " #cls, "[dataset][mapping]") { check_class(#cls); }

SFX_MAPPING_DATASET_CLASS(human)
SFX_MAPPING_DATASET_CLASS(cup)
SFX_MAPPING_DATASET_CLASS(glasses)
SFX_MAPPING_DATASET_CLASS(airplane)
SFX_MAPPING_DATASET_CLASS(ant)
SFX_MAPPING_DATASET_CLASS(chair)
SFX_MAPPING_DATASET_CLASS(octopus)
SFX_MAPPING_DATASET_CLASS(table)
SFX_MAPPING_DATASET_CLASS(teddy)
SFX_MAPPING_DATASET_CLASS(hand)
SFX_MAPPING_DATASET_CLASS(plier)
SFX_MAPPING_DATASET_CLASS(fish)
SFX_MAPPING_DATASET_CLASS(bird)
SFX_MAPPING_DATASET_CLASS(spring)
SFX_MAPPING_DATASET_CLASS(armadillo)
SFX_MAPPING_DATASET_CLASS(bust)
SFX_MAPPING_DATASET_CLASS(mech)
SFX_MAPPING_DATASET_CLASS(bearing)
SFX_MAPPING_DATASET_CLASS(vase)
SFX_MAPPING_DATASET_CLASS(fourleg)
