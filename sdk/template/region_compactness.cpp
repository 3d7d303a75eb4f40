// region-compactness: an example measuring function for the sfx SDK.
//
// φ(R) = 4π·area(R) / (length of ∂R)², the isoperimetric ratio of the region: 1 for a flat disc,
// close to 0 for a long thin band. Regions without boundary (a graph with one node) get 0.
// Invariant under rotation, translation and uniform scale (a ratio of area to length²).
#include <cmath>

#include <sfx/plugin.hpp>

namespace {

class RegionCompactness final : public sfx::MeasuringFunction {
 public:
  explicit RegionCompactness(const sfx::Params& params) : power_(params.get_real("power")) {}

  std::vector<double> evaluate(const sfx::SizeGraphInput& input) const override {
    const sfx::SkeletalGraph& g = input.graph;
    std::vector<double> phi(g.node_count(), 0.0);
    for (std::size_t r = 0; r < g.node_count(); ++r) {
      double perimeter = 0;
      for (sfx::ArcId a : g.nodes[r].boundary) perimeter += g.arcs[a].length;
      if (perimeter > 0) phi[r] = std::pow(4 * M_PI * g.nodes[r].area / (perimeter * perimeter), power_);
    }
    return phi;
  }

 private:
  double power_;
};

}  // namespace

SFX_PLUGIN_LIBRARY(region_compactness, "1.0.0") {
  registrar.add(sfx::make_measuring_plugin<RegionCompactness>(
      {"region-compactness",
       library_version,
       "isoperimetric ratio 4π·area/perimeter² of each region",
       "φ(R) = (4π·area(R) / L(∂R)²)^power, L the total length of the region's boundary "
       "components; 0 for a region without boundary. Invariant under similarity transforms.",
       {sfx::ParamSpec::real("power", 1.0, 0.1, 10.0, "exponent applied to the ratio")}}));
}
