// Measuring function `area`: area of the region (paper 4.3).
#include <sfx/plugin.hpp>
#include <sfx/region_measures.hpp>

namespace {

using namespace sfx;

class Area final : public MeasuringFunction {
 public:
  explicit Area(const Params&) {}
  std::vector<double> evaluate(const SizeGraphInput& input) const override {
    std::vector<double> out;
    out.reserve(input.graph.nodes.size());
    for (const Region& r : input.graph.nodes) out.push_back(r.area);
    return require_finite(std::move(out), "area");
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(area, "1.0.0") {
  registrar.add(sfx::make_measuring_plugin<Area>(
      {"area",
       library_version,
       "area of the region (paper 4.3)",
       "phi(v_R) = area(R): the sum of the areas of the triangles of the region R, the triangles "
       "cut by a level set counted by their clipped pieces (Region::area). Invariances: the mesh "
       "is normalized into the unit sphere before any plugin runs, so the value is invariant under"
       " translation and uniform scaling of the input; it depends only on Euclidean distances and "
       "areas, so it is invariant under rotations and reflections as well, whenever the skeletal "
       "graph itself is (i.e. the mapping function f is invariant).",
       {}}));
}
