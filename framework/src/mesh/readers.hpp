// The per-format parsers behind read_polygon_soup (content already decompressed).
#pragma once

#include <string>
#include <string_view>

#include <sfx/mesh_io.hpp>

namespace sfx::detail {

PolygonSoup parse_off(std::string_view content, const std::string& source);
PolygonSoup parse_obj(std::string_view content, const std::string& source);
PolygonSoup parse_stl(std::string_view content, const std::string& source);
PolygonSoup parse_ply(const std::string& content, const std::string& source);

// Largest vertex/face count a header may declare before any allocation: each element needs at
// least `min_bytes` of the remaining content.
void check_declared_count(std::size_t declared, std::size_t min_bytes, std::size_t available,
                          const char* what, const std::string& where);

}  // namespace sfx::detail
