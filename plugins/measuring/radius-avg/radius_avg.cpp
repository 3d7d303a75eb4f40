// Measuring function `radius-avg`: average distance of the region barycenter from its vertices
// (paper 4.3, r_av). The algorithm is in sfx/measures.hpp.
#include <sfx/measures.hpp>
#include <sfx/plugin.hpp>

namespace {

using namespace sfx;

// One component of the radii of every region.
std::vector<double> radii(const SizeGraphInput& input, double RegionRadii::*which) {
  std::vector<double> out;
  for (const auto& r : region_radii(input.graph)) out.push_back(r.*which);
  return out;
}

class RadiusAvg final : public MeasuringFunction {
 public:
  explicit RadiusAvg(const Params&) {}
  std::vector<double> evaluate(const SizeGraphInput& input) const override {
    return radii(input, &RegionRadii::mean);
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(radius_avg, "1.0.0") {
  registrar.add(sfx::make_measuring_plugin<RadiusAvg>({
      "radius-avg", "1.0.0",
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
