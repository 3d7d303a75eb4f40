// The per-format parsers behind read_polygon_soup (content already decompressed).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <sfx/mesh/mesh_io.hpp>

namespace sfx::detail {

// Element counts beyond which the mesh would be refused anyway (MeshLoadOptions::max_faces),
// checked while reading: a header count or a decompression bomb must not make the reader
// allocate gigabytes for a mesh that build_mesh() then refuses. 0 = no limit.
struct ReadLimits {
  std::size_t max_faces = 0;     // polygons: each gives at least one triangle
  std::size_t max_vertices = 0;  // 3 * max_faces: every vertex must be a corner of some triangle
};
ReadLimits read_limits(const MeshLoadOptions& options);
// Throws when `count` vertices (or faces) exceed the limit: "<source>:<line>: <lead> <count> vertices,
// more than ..." (line 0: no line). Cheap when within the limit.
void check_limit(std::size_t count, const ReadLimits& limits, bool vertices, const std::string& source,
                 std::size_t line, const char* lead);

PolygonSoup parse_off(std::string_view content, const std::string& source, const ReadLimits& limits = {});
PolygonSoup parse_obj(std::string_view content, const std::string& source, const ReadLimits& limits = {});
PolygonSoup parse_stl(std::string_view content, const std::string& source, const ReadLimits& limits = {});

// What parse_ply keeps: a mesh (vertex x y z, face vertex_indices; a 'face' element is required)
// or an oriented point cloud (vertex x y z nx ny nz into soup.normals; no faces). Every other
// element and property is checked and skipped. Vertex coordinates keep their declared precision
// (float widened, double exact); ascii files also give vertex_lines and face_lines.
enum class PlyRead { mesh, oriented_points };
PolygonSoup parse_ply(std::string_view content, const std::string& source, const ReadLimits& limits = {},
                      PlyRead what = PlyRead::mesh);

// Largest vertex/face count a header may declare before any allocation: each element needs at
// least `min_bytes` of the remaining content.
void check_declared_count(std::size_t declared, std::size_t min_bytes, std::size_t available, const char* what,
                          const std::string& where);

// Triple products overflow for coordinates beyond ~1e102, squared lengths beyond ~1e154, and
// both vanish at the reciprocal scales: a good mesh would be "zero-area", wrongly oriented or
// collapsed by normalize(). Returns k such that scaling by 2^k (exact: no rounding) brings the largest
// |coordinate| into [0.5, 1), or 0 when the coordinates are within [2^-300, 2^300] already or
// some coordinate is not finite (validation reports that on the original values).
int unit_scale_exponent(const std::vector<Vec3>& vertices);

// `vertices` itself when unit_scale_exponent() is 0, else a copy scaled by 2^k in `storage`.
const std::vector<Vec3>& at_unit_scale(const std::vector<Vec3>& vertices, std::vector<Vec3>& storage);

}  // namespace sfx::detail
