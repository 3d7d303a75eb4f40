// Measuring function `radius-max`: maximum distance of the region barycenter from its vertices
// (paper 4.3, r_max).
#include <sfx/plugin.hpp>
#include <sfx/region_measures.hpp>

namespace {

using namespace sfx;

class RadiusMax final : public MeasuringFunction {
 public:
  explicit RadiusMax(const Params&) {}
  std::vector<double> evaluate(const SizeGraphInput& input) const override {
    std::vector<double> out;
    for (const RegionRadii& r : region_radii(input.graph)) out.push_back(r.max);
    return out;
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(radius_max, "1.0.0") {
  registrar.add(sfx::make_measuring_plugin<RadiusMax>(
      {"radius-max",
       library_version,
       "maximum distance of the region barycenter from its vertices (paper 4.3, r_max)",
       "phi(v_R) = max over the vertices v of R of |C - v|, where C is the barycenter of the "
       "triangles of R (Region::barycenter: the area-weighted centroid of its clipped triangle "
       "pieces, the node's embedding) and the vertices of R are its original mesh vertices and the"
       " contour points on its boundary (Region::vertices). Invariances: the mesh is normalized "
       "into the unit sphere before any plugin runs, so the value is invariant under translation "
       "and uniform scaling of the input; it depends only on Euclidean distances and areas, so it "
       "is invariant under rotations and reflections as well, whenever the skeletal graph itself "
       "is (i.e. the mapping function f is invariant).",
       {}}));
}
