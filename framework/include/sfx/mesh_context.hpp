// The framework's MeshContext: per-mesh values computed lazily, once, whichever thread asks first.
#pragma once

#include <mutex>

#include <sfx/plugin.hpp>

namespace sfx {

class LazyMeshContext final : public MeshContext {
 public:
  explicit LazyMeshContext(const TriangleMesh& mesh) : mesh_(mesh) {}
  const std::array<Vec3, 6>& box_face_centers() const override;

 private:
  const TriangleMesh& mesh_;
  mutable std::once_flag box_once_;
  mutable std::array<Vec3, 6> box_face_centers_{};
};

}  // namespace sfx
