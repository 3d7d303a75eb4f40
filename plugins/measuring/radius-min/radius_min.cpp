// Measuring function `radius-min`: minimum distance of the region barycenter from its vertices
// (paper 4.3, r_min).
#include <sfx/plugin.hpp>
#include <sfx/region_measures.hpp>

namespace {

using namespace sfx;

class RadiusMin final : public MeasuringFunction {
 public:
  explicit RadiusMin(const Params&) {}
  std::vector<double> evaluate(const SizeGraphInput& input) const override {
    std::vector<double> out;
    for (const RegionRadii& r : region_radii(input.graph)) out.push_back(r.min);
    return out;
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(radius_min, "1.0.0") {
  registrar.add(sfx::make_measuring_plugin<RadiusMin>(
      {"radius-min",
       library_version,
       "minimum distance of the region barycenter from its vertices (paper 4.3, r_min)",
       "phi(v_R) = min over the vertices v of R of |C - v|, where C is the barycenter of the "
       "triangles of R (Region::barycenter: the area-weighted centroid of its clipped triangle "
       "pieces, the node's embedding) and the vertices of R are its original mesh vertices and the"
       " contour points on its boundary (Region::vertices). Invariances: the mesh is normalized "
       "into the unit sphere before any plugin runs, so the value is invariant under translation "
       "and uniform scaling of the input; it depends only on Euclidean distances and areas, so it "
       "is invariant under rotations and reflections as well, whenever the skeletal graph itself "
       "is (i.e. the mapping function f is invariant).",
       {}}));
}
