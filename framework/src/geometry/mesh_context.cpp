#include <sfx/geometry/mesh_context.hpp>

#include <boost/core/demangle.hpp>

#include <sfx/error.hpp>
#include <sfx/geometry/bounding.hpp>

namespace sfx {

const std::array<Vec3, 6>& LazyMeshContext::box_face_centers() const {
  std::call_once(box_once_,
                 [this] { box_face_centers_ = oriented_bounding_box(mesh_.vertices).face_centers_by_area(); });
  return box_face_centers_;
}

std::shared_ptr<const void> LazyMeshContext::shared_object(
    const std::string& key, const std::type_info& type,
    const std::function<std::shared_ptr<const void>()>& make) const {
  std::shared_ptr<Slot> slot;
  {
    const std::lock_guard<std::mutex> lock(slots_mutex_);
    auto& entry = slots_[key];
    if (!entry) entry = std::make_shared<Slot>(type);
    slot = entry;
  }
  if (slot->type != std::type_index(type))
    throw PluginError("mesh context: the shared object '" + key + "' was made as " +
                      boost::core::demangle(slot->type.name()) + " and is now asked for as " +
                      boost::core::demangle(type.name()) + "; one key must name one type");
  // Outside the map's lock: make() may be slow and may itself ask for other shared objects.
  const std::lock_guard<std::mutex> lock(slot->mutex);
  if (!slot->value) {
    std::shared_ptr<const void> value = make();  // if it throws, nothing is kept
    if (!value) throw PluginError("mesh context: make() of the shared object '" + key + "' returned null");
    slot->value = std::move(value);
  }
  return slot->value;
}

}  // namespace sfx

namespace sfx {

std::unique_ptr<MeshContext> make_mesh_context(const TriangleMesh& mesh) {
  return std::make_unique<LazyMeshContext>(mesh);
}

}  // namespace sfx
