// Measuring function `mapping-value`: mean of the mapping function over the region (Reeb-graph
// persistence; not in the paper).
#include <sfx/plugin.hpp>
#include <sfx/region_measures.hpp>

namespace {

using namespace sfx;

class MappingValue final : public MeasuringFunction {
 public:
  explicit MappingValue(const Params&) {}
  std::vector<double> evaluate(const SizeGraphInput& input) const override {
    std::vector<double> out;
    out.reserve(input.graph.nodes.size());
    for (const Region& r : input.graph.nodes) out.push_back(r.f_mean);
    return require_finite(std::move(out), "mean of f");
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(mapping_value, "1.0.0") {
  registrar.add(sfx::make_measuring_plugin<MappingValue>(
      {"mapping-value",
       library_version,
       "mean of the mapping function over the region (Reeb-graph persistence; not in the paper)",
       "phi(v_R) = the area-weighted mean of f over R (Region::f_mean). Not one of the paper's "
       "measuring functions: with it the size function of (G^f, phi) is the classic 0-dimensional "
       "persistence of f on its Reeb graph. It has exactly the invariances of the mapping function"
       " f.",
       {}}));
}
