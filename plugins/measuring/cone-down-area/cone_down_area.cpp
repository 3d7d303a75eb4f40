// Measuring function `cone-down-area`: pseudo-cone area over the descending boundary B-(R)
// (paper 4.3).
#include <sfx/plugin.hpp>
#include <sfx/region_measures.hpp>

namespace {

using namespace sfx;

class ConeDownArea final : public MeasuringFunction {
 public:
  explicit ConeDownArea(const Params&) {}
  // Each component B_i of the boundary side is the base of a pseudo-cone with apex at its
  // barycenter (the length-weighted centroid of the polyline).
  std::vector<double> evaluate(const SizeGraphInput& input) const override {
    return require_finite(
        boundary_side_sums(input.graph, BoundarySide::descending,
                           [](const BoundaryComponent& arc) { return pseudo_cone_area(arc.polyline, arc.barycenter); }),
        "pseudo-cone area");
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(cone_down_area, "1.0.0") {
  registrar.add(sfx::make_measuring_plugin<ConeDownArea>(
      {"cone-down-area",
       library_version,
       "pseudo-cone area over the descending boundary B-(R) (paper 4.3)",
       "phi(v_R) = sum over the components B_i of B-(R) (descending contours: R is the upper "
       "region) of the lateral area of the pseudo-cone whose base is the closed polyline of B_i "
       "and whose vertex is the barycenter of B_i (the length-weighted centroid of the polyline): "
       "sum over consecutive polyline points p_k, p_k+1 of area(triangle(apex, p_k, p_k+1)). For a"
       " planar contour the cone is flat and the value is the area the contour encloses (pi r^2 "
       "for a circle). Zero on minima and maxima, as boundary-down-length. Invariances: the mesh "
       "is normalized into the unit sphere before any plugin runs, so the value is invariant under"
       " translation and uniform scaling of the input; it depends only on Euclidean distances and "
       "areas, so it is invariant under rotations and reflections as well, whenever the skeletal "
       "graph itself is (i.e. the mapping function f is invariant).",
       {}}));
}
