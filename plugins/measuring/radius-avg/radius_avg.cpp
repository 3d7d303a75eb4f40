// Measuring function `radius-avg`: average distance of the region barycenter from its vertices
// (paper 4.3, r_av).
#include <sfx/plugin.hpp>
#include <sfx/region_measures.hpp>

namespace {

using namespace sfx;

class RadiusAvg final : public MeasuringFunction {
 public:
  explicit RadiusAvg(const Params&) {}
  std::vector<double> evaluate(const SizeGraphInput& input) const override {
    std::vector<double> out;
    for (const RegionRadii& r : region_radii(input.graph)) out.push_back(r.mean);
    return out;
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(radius_avg, "1.0.0") {
  registrar.add(sfx::make_measuring_plugin<RadiusAvg>(
      {"radius-avg",
       library_version,
       "average distance of the region barycenter from its vertices (paper 4.3, r_av)",
       "phi(v_R) = (1/|V(R)|) * sum over the vertices v of R of |C - v| (plain mean over the "
       "vertices), where C is the barycenter of the triangles of R (Region::barycenter: the "
       "area-weighted centroid of its clipped triangle pieces, the node's embedding) and V(R) are "
       "its original mesh vertices and the contour points on its boundary (Region::vertices). "
       "Invariances: the mesh is normalized into the unit sphere before any plugin runs, so the "
       "value is invariant under translation and uniform scaling of the input; it depends only on "
       "Euclidean distances and areas, so it is invariant under rotations and reflections as well,"
       " whenever the skeletal graph itself is (i.e. the mapping function f is invariant).",
       {}}));
}
