// Strict Wavefront OBJ parser (polygonal subset). Unlike OpenMesh's reader it keeps faces with
// repeated indices and vertices whose coordinates fail to parse (so validation reports them
// instead of indices silently shifting), reads double coordinates, and refuses statements it
// cannot represent (free-form curves and surfaces) rather than ignoring them.
#include <cstdint>
#include <string>

#include "readers.hpp"
#include "text_scanner.hpp"

namespace sfx::detail {
namespace {

bool is_ignored_statement(std::string_view k) {
  // Attributes and groupings with no effect on the surface; 'l' and 'p' are polylines and points.
  return k == "vt" || k == "vn" || k == "vp" || k == "g" || k == "o" || k == "s" || k == "usemtl" || k == "mtllib" ||
         k == "l" || k == "p" || k == "mg" || k == "lod" || k == "usemap" || k == "maplib" || k == "shadow_obj" ||
         k == "trace_obj" || k == "bevel" || k == "c_interp" || k == "d_interp";
}

bool is_freeform_statement(std::string_view k) {
  return k == "cstype" || k == "deg" || k == "bmat" || k == "step" || k == "curv" || k == "curv2" || k == "surf" ||
         k == "parm" || k == "trim" || k == "hole" || k == "scrv" || k == "sp" || k == "end" || k == "con" ||
         k == "ctech" || k == "stech";
}

}  // namespace

PolygonSoup parse_obj(std::string_view content, const std::string& source, const ReadLimits& limits) {
  TextScanner in(content, source);
  PolygonSoup soup;
  soup.source = source;
  bool any_statement = false;
  while (in.advance_to_content()) {
    any_statement = true;
    const std::string_view key = in.token_on_line();
    if (key == "v") {
      auto element = [&] { return "vertex " + std::to_string(soup.vertices.size()); };
      double v[7];
      int n = 0;
      while (in.line_has_more()) {
        const std::string_view t = in.token_on_line();
        if (n == 7) in.fail(element() + " has more than 7 values (expected x y z [w] [r g b])");
        if (!parse_double(t, v[n])) in.fail(element() + ": " + quote(t) + not_a_double(t));
        ++n;
      }
      if (n < 3) in.fail(element() + " has " + std::to_string(n) + " coordinates; expected x y z");
      if (n == 5) in.fail(element() + " has 5 values (expected x y z [w] [r g b])");
      if (n == 4 || n == 7) {
        const double w = v[3];
        if (w != 1.0) {
          if (w == 0.0) in.fail(element() + " has homogeneous weight w = 0 (a point at infinity)");
          v[0] /= w;
          v[1] /= w;
          v[2] /= w;
        }
      }
      check_limit(soup.vertices.size() + 1, limits, true, source, in.line(), "the file holds at least");
      soup.vertex_lines.push_back(in.line());
      soup.vertices.push_back({v[0], v[1], v[2]});
    } else if (key == "f" || key == "fo") {
      auto element = [&] { return "face " + std::to_string(soup.faces.size()); };
      std::vector<VertexId> face;
      while (in.line_has_more()) {
        const std::string_view t = in.token_on_line();
        // v, v/vt, v//vn or v/vt/vn: only the position index matters here.
        const std::string_view pos = t.substr(0, t.find('/'));
        std::int64_t idx = 0;
        if (!parse_signed(pos, idx)) in.fail(element() + ": " + quote(t) + " is not a vertex reference");
        if (idx == 0) in.fail(element() + ": vertex index 0 is invalid; OBJ indices start at 1");
        std::int64_t resolved = idx - 1;
        if (idx < 0) {
          // Relative to the vertices read so far: -1 is the last one.
          resolved = static_cast<std::int64_t>(soup.vertices.size()) + idx;
          if (resolved < 0)
            in.fail(element() + ": relative index " + std::to_string(idx) + " refers before the first vertex (only " +
                    std::to_string(soup.vertices.size()) + " vertices precede this line)");
        }
        if (resolved > static_cast<std::int64_t>(UINT32_MAX))
          in.fail(element() + ": vertex index " + std::to_string(idx) + " exceeds 2^32 - 1");
        face.push_back(static_cast<VertexId>(resolved));
      }
      check_limit(soup.faces.size() + 1, limits, false, source, in.line(), "the file holds at least");
      soup.face_lines.push_back(in.line());
      soup.faces.push_back(std::move(face));
    } else if (is_ignored_statement(key)) {
      in.rest_of_line();
    } else if (is_freeform_statement(key)) {
      in.fail("free-form geometry statement " + quote(key) + " is not supported; export the model as polygons");
    } else {
      in.fail("unknown OBJ statement " + quote(key) + "; expected v, f, vt, vn, g, o, s, usemtl, mtllib ...");
    }
  }
  if (!any_statement) throw MeshError(source + ": the file is empty (no OBJ statements)");
  return soup;
}

}  // namespace sfx::detail
