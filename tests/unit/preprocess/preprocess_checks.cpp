#include "preprocess_checks.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <limits>
#include <sfx/graph/skeleton.hpp>
#include <sfx/persistence/persistence.hpp>

#include "support/shapes.hpp"

namespace sfx::testing {

PolygonSoup soup_of(const TriangleMesh& mesh) {
  PolygonSoup soup;
  soup.source = mesh.source;
  soup.vertices = mesh.vertices;
  for (const Triangle& t : mesh.triangles) soup.faces.push_back({t[0], t[1], t[2]});
  return soup;
}

PreprocessStep step(const std::string& name, const Params& p) { return {name, p}; }

Params params(std::initializer_list<std::pair<const char*, ParamValue>> values) {
  Params p;
  for (const auto& [k, v] : values) p.set(k, v);
  return p;
}

SizeFunction barycenter_size_function(const TriangleMesh& mesh) {
  const ScalarField f = distance_field(mesh, area_barycenter(mesh));
  const SkeletalGraph graph = build_skeletal_graph(mesh, f);
  std::vector<double> f_means;  // the measuring function mapping-value
  for (const Region& r : graph.nodes) f_means.push_back(r.f_mean);
  return size_function(graph, f_means);
}

double directed_hausdorff(const std::vector<Vec3>& a, const std::vector<Vec3>& b, std::size_t stride) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); i += stride) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& q : b) best = std::min(best, distance(a[i], q));
    worst = std::max(worst, best);
  }
  return worst;
}

double change(const PreprocessReport& report, std::size_t index, const std::string& key) {
  REQUIRE(index < report.steps.size());
  const auto it = report.steps[index].changes.find(key);
  INFO("step " << report.steps[index].step << " counter " << key);
  REQUIRE(it != report.steps[index].changes.end());
  return it->second;
}

}  // namespace sfx::testing
