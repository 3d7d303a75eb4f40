// The bounding-box measuring functions: kept apart from measures.cpp because they depend on the
// oriented bounding box of the geometry concern.
#include <sfx/bounding.hpp>
#include <sfx/measures.hpp>

namespace sfx {

std::vector<double> bounding_box_pair_distances(const TriangleMesh& mesh, const SkeletalGraph& graph,
                                                int pair) {
  if (graph.nodes.empty()) return {};
  return face_pair_distances(graph, oriented_bounding_box(mesh.vertices).face_centers_by_area(), pair);
}

std::vector<double> bounding_box_pair_distances(const SizeGraphInput& input, int pair) {
  if (!input.context) return bounding_box_pair_distances(input.mesh, input.graph, pair);
  if (input.graph.nodes.empty()) return {};
  return face_pair_distances(input.graph, input.context->box_face_centers(), pair);
}

}  // namespace sfx
