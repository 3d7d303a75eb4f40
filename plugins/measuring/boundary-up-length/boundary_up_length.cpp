// Measuring function `boundary-up-length`: length of the ascending boundary B+(R) (paper 4.3).
#include <sfx/plugin.hpp>
#include <sfx/region_measures.hpp>

namespace {

using namespace sfx;

class BoundaryUpLength final : public MeasuringFunction {
 public:
  explicit BoundaryUpLength(const Params&) {}
  std::vector<double> evaluate(const SizeGraphInput& input) const override {
    return require_finite(boundary_side_sums(input.graph, BoundarySide::ascending,
                                             [](const BoundaryComponent& arc) { return arc.length; }),
                          "boundary length");
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(boundary_up_length, "1.0.0") {
  registrar.add(sfx::make_measuring_plugin<BoundaryUpLength>(
      {"boundary-up-length",
       library_version,
       "length of the ascending boundary B+(R) (paper 4.3)",
       "phi(v_R) = sum of the lengths of the components of B+(R), the contours of R whose outgoing"
       " direction is ascending (f increases walking out of R: the arcs where R is the lower "
       "region). Paper convention: if all outgoing directions of B(R) are ascending, R is a "
       "minimum and the length of B+(R) is taken to be zero; taken literally, so phi is 0 on "
       "minima (where B+(R) is the whole boundary) and on maxima (where B+(R) is empty), i.e. on "
       "every leaf of the graph. Invariances: the mesh is normalized into the unit sphere before "
       "any plugin runs, so the value is invariant under translation and uniform scaling of the "
       "input; it depends only on Euclidean distances and areas, so it is invariant under "
       "rotations and reflections as well, whenever the skeletal graph itself is (i.e. the mapping"
       " function f is invariant).",
       {}}));
}
