// Measuring function `mapping-value`: mean of the mapping function over the region (Reeb-graph
// persistence; not in the paper). The algorithm is in sfx/measures.hpp.
#include <sfx/measures.hpp>
#include <sfx/plugin.hpp>

namespace {

using namespace sfx;

class MappingValue final : public MeasuringFunction {
 public:
  explicit MappingValue(const Params&) {}
  std::vector<double> evaluate(const SizeGraphInput& input) const override {
    return mapping_values(input.graph);
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(mapping_value, "1.0.0") {
  registrar.add(sfx::make_measuring_plugin<MappingValue>({
      "mapping-value", "1.0.0",
      "mean of the mapping function over the region (Reeb-graph persistence; not in the paper)",
      "phi(v_R) = the area-weighted mean of f over R (Region::f_mean). Not one of the paper's "
      "measuring functions: with it the size function of (G^f, phi) is the classic 0-dimensional "
      "persistence of f on its Reeb graph. It has exactly the invariances of the mapping function"
      " f.",
      {}}));
}
