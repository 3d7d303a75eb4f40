// STL parser, ASCII and binary. STL stores positions per triangle corner; corners at exactly the
// same position become one vertex. Unlike OpenMesh's reader, triangles that collapse when welded
// are kept (validation reports them as degenerate) and a binary triangle count that does not
// match the file size is an error instead of a read loop over garbage.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>

#include "core/byte_order.hpp"
#include "readers.hpp"
#include "text_scanner.hpp"

namespace sfx::detail {
namespace {

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

// Corners (3 per triangle) -> shared vertices by exact position, numbered by first appearance.
void weld(const std::vector<Vec3>& corners, PolygonSoup& soup) {
  const std::size_t n = corners.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  auto key_less = [&](std::uint32_t a, std::uint32_t b) {
    const Vec3 &p = corners[a], &q = corners[b];
    if (p.x != q.x) return p.x < q.x;
    if (p.y != q.y) return p.y < q.y;
    if (p.z != q.z) return p.z < q.z;
    return a < b;
  };
  auto finite = [&](std::uint32_t a) {
    return std::isfinite(corners[a].x) && std::isfinite(corners[a].y) && std::isfinite(corners[a].z);
  };
  // Non-finite corners are never merged (NaN has no order); validation reports each of them.
  auto mid = std::stable_partition(order.begin(), order.end(), finite);
  std::sort(order.begin(), mid, key_less);
  std::vector<std::uint32_t> group(n);  // corner -> representative (first corner of equal run)
  for (auto it = order.begin(); it != order.end();) {
    auto end = it + 1;
    if (it < mid)
      while (end != mid && corners[*end] == corners[*it]) ++end;
    const std::uint32_t rep = *std::min_element(it, end);
    for (auto j = it; j != end; ++j) group[*j] = rep;
    it = end;
  }
  std::vector<VertexId> id(n, UINT32_MAX);
  soup.faces.assign(n / 3, std::vector<VertexId>(3));
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t rep = group[c];
    if (id[rep] == UINT32_MAX) {
      id[rep] = static_cast<VertexId>(soup.vertices.size());
      soup.vertices.push_back(corners[c]);
    }
    soup.faces[c / 3][c % 3] = id[rep];
  }
}

using detail::load_le32;

float read_f32_le(const unsigned char* p) { return detail::float_from_bits(load_le32(p)); }

PolygonSoup parse_binary(std::string_view content, const std::string& source, const ReadLimits& limits) {
  if (content.size() < 84)
    throw MeshError(source + ": binary STL is " + std::to_string(content.size()) +
                    " bytes, shorter than its 84-byte header; the file is truncated");
  const auto* bytes = reinterpret_cast<const unsigned char*>(content.data());
  const std::uint64_t n = load_le32(bytes + 80);
  const std::uint64_t expected = 84 + 50 * n;
  if (content.size() != expected) {
    const std::uint64_t size = content.size(), records = (size - 84) / 50;
    std::string why;
    if (size < expected)
      why = "the file is truncated, the count is wrong, or it is not an STL file";
    else if ((size - 84) % 50 == 0)
      why = "the file holds " + std::to_string(records) +
            " whole 50-byte triangle records, so the count (bytes "
            "80-83) is probably wrong; rewrite it as " +
            std::to_string(records) + " if the data is intact";
    else
      why = std::to_string(size - expected) +
            " bytes follow the last declared triangle: the count is wrong, data "
            "was appended, or it is not an STL file";
    throw MeshError(source + ": binary STL header declares " + std::to_string(n) + " triangles (" +
                    std::to_string(expected) + " bytes) but the file has " + std::to_string(size) + " bytes; " + why);
  }
  check_limit(n, limits, false, source, 0, "the binary STL header declares");
  std::vector<Vec3> corners;
  corners.reserve(3 * n);
  for (std::uint64_t t = 0; t < n; ++t) {
    const unsigned char* rec = bytes + 84 + 50 * t + 12;  // skip the normal
    for (int c = 0; c < 3; ++c)
      corners.push_back({read_f32_le(rec + 12 * c), read_f32_le(rec + 12 * c + 4), read_f32_le(rec + 12 * c + 8)});
  }
  PolygonSoup soup;
  soup.source = source;
  weld(corners, soup);
  return soup;
}

void expect_keyword(TextScanner& in, std::string_view word, const std::string& context) {
  if (!in.advance_to_content())
    in.fail("the file ends inside " + context + " (expected '" + std::string(word) + "'); the file is truncated");
  const std::string_view t = in.token_on_line();
  if (!iequals(t, word)) in.fail("expected '" + std::string(word) + "' in " + context + ", found " + quote(t));
}

PolygonSoup parse_ascii(std::string_view content, const std::string& source, const ReadLimits& limits) {
  TextScanner in(content, source, '\0');
  expect_keyword(in, "solid", "the header");
  in.rest_of_line();  // the solid's name
  std::vector<Vec3> corners;
  std::vector<std::size_t> lines;
  for (;;) {
    if (!in.advance_to_content()) in.fail("the file ends without 'endsolid'; the file is truncated");
    const std::size_t facet_line = in.line();
    const std::string_view t = in.token_on_line();
    if (iequals(t, "endsolid")) {
      in.rest_of_line();
      break;
    }
    check_limit(lines.size() + 1, limits, false, source, facet_line, "the file holds at least");
    const std::string context = "facet " + std::to_string(lines.size());
    if (!iequals(t, "facet")) in.fail("expected 'facet' or 'endsolid', found " + quote(t));
    in.rest_of_line();  // "normal nx ny nz": recomputed from the vertices, never trusted
    expect_keyword(in, "outer", context);
    expect_keyword(in, "loop", context);
    for (int c = 0; c < 3; ++c) {
      expect_keyword(in, "vertex", context);
      double v[3];
      for (double& x : v) {
        const std::string_view n = in.token_on_line();
        if (n.empty()) in.fail(context + ": a vertex needs three coordinates");
        if (!parse_double(n, x)) in.fail(context + ": " + quote(n) + not_a_double(n));
      }
      if (in.line_has_more()) in.fail(context + ": unexpected " + quote(in.token_on_line()) + " after a vertex");
      corners.push_back({v[0], v[1], v[2]});
    }
    if (!in.advance_to_content()) in.fail("the file ends inside " + context + "; the file is truncated");
    const std::string_view end = in.token_on_line();
    if (iequals(end, "vertex")) in.fail(context + " has more than three vertices; STL facets are triangles");
    if (!iequals(end, "endloop")) in.fail("expected 'endloop' in " + context + ", found " + quote(end));
    expect_keyword(in, "endfacet", context);
    lines.push_back(facet_line);
  }
  if (in.advance_to_content()) in.fail("unexpected data " + quote(in.token_on_line()) + " after 'endsolid'");
  PolygonSoup soup;
  soup.source = source;
  weld(corners, soup);
  soup.face_lines = std::move(lines);
  return soup;
}

}  // namespace

PolygonSoup parse_stl(std::string_view content, const std::string& source, const ReadLimits& limits) {
  if (content.empty()) throw MeshError(source + ": the file is empty");
  // Binary files may also begin with "solid"; a size matching the binary layout decides.
  if (content.size() >= 84) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(content.data());
    if (content.size() == 84 + 50 * std::uint64_t(load_le32(bytes + 80))) return parse_binary(content, source, limits);
  }
  // ASCII STL never holds NUL bytes; binary files nearly always do (high bytes of the count).
  const std::size_t first = content.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && content.size() - first >= 5 && iequals(content.substr(first, 5), "solid") &&
      content.find('\0') == std::string_view::npos)
    return parse_ascii(content, source, limits);
  return parse_binary(content, source, limits);
}

}  // namespace sfx::detail
