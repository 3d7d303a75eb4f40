// The triangle mesh every stage sees: an indexed face set, validated (closed, 2-manifold,
// one component, no degenerate faces) and normalized into the unit sphere before any plugin runs.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <sfx/geometry.hpp>

namespace sfx {

using VertexId = std::uint32_t;
using FaceId = std::uint32_t;
using Triangle = std::array<VertexId, 3>;

// p_normalized = (p_original - center) * scale. Recorded so results can be mapped back.
struct Normalization {
  Vec3 center{0, 0, 0};
  double scale = 1.0;
};

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;  // counter-clockwise seen from outside
  Normalization normalization;      // identity until normalize() is applied
  std::string source;               // file it came from (for messages); may be empty

  std::size_t vertex_count() const { return vertices.size(); }
  std::size_t face_count() const { return triangles.size(); }
};

}  // namespace sfx
