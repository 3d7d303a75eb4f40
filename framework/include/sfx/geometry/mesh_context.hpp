// The framework's MeshContext: per-mesh values computed lazily, once, whichever thread asks first
// (what make_mesh_context returns).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <typeindex>

#include <sfx/plugin.hpp>

namespace sfx {

class LazyMeshContext final : public MeshContext {
 public:
  explicit LazyMeshContext(const TriangleMesh& mesh) : mesh_(mesh) {}
  const std::array<Vec3, 6>& box_face_centers() const override;
  std::shared_ptr<const void> shared_object(const std::string& key, const std::type_info& type,
                                            const std::function<std::shared_ptr<const void>()>& make) const override;

 private:
  struct Slot {
    explicit Slot(const std::type_info& t) : type(t) {}
    std::type_index type;
    std::mutex mutex;  // held while make() runs: concurrent first callers wait for it
    std::shared_ptr<const void> value;
  };
  const TriangleMesh& mesh_;
  mutable std::mutex slots_mutex_;
  mutable std::map<std::string, std::shared_ptr<Slot>> slots_;
  mutable std::once_flag box_once_;
  mutable std::array<Vec3, 6> box_face_centers_{};
};

}  // namespace sfx
