// Measuring function `area`: area of the region (paper 4.3). The algorithm is in sfx/measures.hpp.
#include <sfx/measures.hpp>
#include <sfx/plugin.hpp>

namespace {

using namespace sfx;

class Area final : public MeasuringFunction {
 public:
  explicit Area(const Params&) {}
  std::vector<double> evaluate(const SizeGraphInput& input) const override {
    return region_areas(input.graph);
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(area, "1.0.0") {
  registrar.add(sfx::make_measuring_plugin<Area>({
      "area", "1.0.0",
      "area of the region (paper 4.3)",
      "phi(v_R) = area(R): the sum of the areas of the triangles of the region R, the triangles "
      "cut by a level set counted by their clipped pieces (Region::area). Invariances: the mesh "
      "is normalized into the unit sphere before any plugin runs, so the value is invariant under"
      " translation and uniform scaling of the input; it depends only on Euclidean distances and "
      "areas, so it is invariant under rotations and reflections as well, whenever the skeletal "
      "graph itself is (i.e. the mapping function f is invariant).",
      {}}));
}
