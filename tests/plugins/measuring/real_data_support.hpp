// Checks every measuring plugin on one SHREC 2007 mesh: the pipeline's normalized mesh, f = the
// distance from the surface barycenter (paper's f^1), G^f with 15 levels.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include <sfx/geometry/mesh_context.hpp>
#include <sfx/graph/skeleton.hpp>
#include <sfx/mesh/mesh_io.hpp>
#include <sfx/region_measures.hpp>

#include "measuring_support.hpp"
#include "support/shapes.hpp"

namespace sfx::test {

inline std::string dataset_mesh(int index) {
  return std::string(SFX_DATASET_DIR) + "/meshes/" + std::to_string(index) + ".off.gz";
}

inline void check_measures_on_mesh(const TriangleMesh& mesh) {
  const auto f = sfx::testing::distance_field(mesh, sfx::testing::area_barycenter(mesh));
  const auto g = build_skeletal_graph(mesh, f);
  std::map<std::string, std::vector<double>> v;
  // One context for all, as the pipeline does: CGAL's oriented bounding box once per mesh.
  const LazyMeshContext context(mesh);
  for (const auto& name : all_measures()) v[name] = make_measure(name)->evaluate(SizeGraphInput{mesh, f, g, &context});
  for (const auto& [name, values] : v) {
    INFO(name);
    REQUIRE(values.size() == g.node_count());
    for (double x : values) {
      CHECK(std::isfinite(x));
      if (name != "mapping-value") CHECK(x >= 0);
    }
  }
  double total = 0;
  for (double a : v["area"]) total += a;
  CHECK(total == Approx(sfx::testing::mesh_area(mesh)).epsilon(1e-9));
  for (NodeId n = 0; n < g.node_count(); ++n) {
    INFO("node " << n);
    CHECK(v["radius-min"][n] <= v["radius-avg"][n]);
    CHECK(v["radius-avg"][n] <= v["radius-max"][n]);
    CHECK(v["mapping-value"][n] >= g.nodes[n].f_min - 1e-12);
    CHECK(v["mapping-value"][n] <= g.nodes[n].f_max + 1e-12);
    if (is_minimum_region(g, n) || is_maximum_region(g, n)) {
      for (const char* name : {"boundary-up-length", "boundary-down-length", "cone-up-area", "cone-down-area"})
        CHECK(v[name][n] == 0);
    } else {
      CHECK(v["boundary-up-length"][n] > 0);
      CHECK(v["boundary-down-length"][n] > 0);
    }
  }
}

}  // namespace sfx::test
