// Measuring function `bbox-pair-1`: distance of the node from the nearer of the bounding-box
// face centres P1, P2 (paper 4.3).
#include <sfx/plugin.hpp>
#include <sfx/region_measures.hpp>

namespace {

using namespace sfx;

class BboxPair1 final : public MeasuringFunction {
 public:
  explicit BboxPair1(const Params&) {}
  std::vector<double> evaluate(const SizeGraphInput& input) const override {
    if (input.graph.nodes.empty()) return {};  // no box needed
    return face_pair_distances(input.graph, box_face_centers(input), 1);
  }
};

}  // namespace

// 1.1.0: the box is searched in the mesh's principal frame.
SFX_PLUGIN_LIBRARY(bbox_pair_1, "1.1.0") {
  registrar.add(sfx::make_measuring_plugin<BboxPair1>(
      {"bbox-pair-1",
       library_version,
       "distance of the node from the nearer of the bounding-box face centres P1, P2 (paper 4.3)",
       "phi(v_R) = phi_{P1,P2}(v_R) = min(|v_R - P1|, |v_R - P2|), where v_R is the node's "
       "embedding (Region::barycenter) and P1..P6 are the centres of the faces of the minimal "
       "oriented bounding box of the mesh (CGAL::oriented_bounding_box, searched in the principal "
       "frame of the vertices), ordered by increasing "
       "face area, so that (P1, P2) is the smallest pair of opposite faces. The box is computed "
       "once per mesh (shared through SizeGraphInput::context). Invariances: translation and uniform scaling (mesh "
       "normalization), "
       "rotation (the box turns with the mesh) when the skeletal graph is invariant; taking the "
       "nearer of the two opposite faces gives invariance under the axial symmetries of the box "
       "(paper 4.3). Not stable when two face areas are nearly equal: their order, hence the pair,"
       " may swap.",
       {}}));
}
