#include <sfx/mesh_context.hpp>

#include <sfx/bounding.hpp>

namespace sfx {

const std::array<Vec3, 6>& LazyMeshContext::box_face_centers() const {
  std::call_once(box_once_, [this] { box_face_centers_ = oriented_bounding_box(mesh_.vertices).face_centers_by_area(); });
  return box_face_centers_;
}

}  // namespace sfx
