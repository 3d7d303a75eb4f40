// PLY (ascii, binary_little_endian, binary_big_endian) read in one pass by sfx's own parser: a
// strict header parse, then the body straight into the soup, each value converted from its
// declared type (float widened to double, double kept exactly). Elements and properties sfx does
// not use are checked (ascii) or measured (binary) and skipped, lists included. The mesh reader and
// read_point_cloud (vertices with normals) share it.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <system_error>
#include <vector>

#include "readers.hpp"
#include "text_scanner.hpp"

namespace sfx::detail {
namespace {

enum class PlyFormat { ascii, binary_le, binary_be };

enum class PlyType : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

struct PlyTypeInfo {
  const char* name;
  const char* alias;
  PlyType type;
  int size;
  double min, max;  // integer types: the values they hold
};

constexpr PlyTypeInfo kTypes[] = {{"char", "int8", PlyType::int8, 1, -128, 127},
                                  {"uchar", "uint8", PlyType::uint8, 1, 0, 255},
                                  {"short", "int16", PlyType::int16, 2, -32768, 32767},
                                  {"ushort", "uint16", PlyType::uint16, 2, 0, 65535},
                                  {"int", "int32", PlyType::int32, 4, -2147483648.0, 2147483647.0},
                                  {"uint", "uint32", PlyType::uint32, 4, 0, 4294967295.0},
                                  {"float", "float32", PlyType::float32, 4, 0, 0},
                                  {"double", "float64", PlyType::float64, 8, 0, 0}};

const PlyTypeInfo& info(PlyType t) { return kTypes[static_cast<int>(t)]; }
bool is_float(PlyType t) { return t == PlyType::float32 || t == PlyType::float64; }
bool is_signed(PlyType t) { return t == PlyType::int8 || t == PlyType::int16 || t == PlyType::int32; }

bool type_named(std::string_view name, PlyType& out) {
  for (const PlyTypeInfo& t : kTypes)
    if (name == t.name || name == t.alias) {
      out = t.type;
      return true;
    }
  return false;
}

// What sfx takes from a property: a vertex coordinate or normal component (the slot in
// Record::values), a face's vertex indices, or nothing.
enum class Role : std::uint8_t { skip, x, y, z, nx, ny, nz, indices };
constexpr const char* kSlotNames[] = {"x", "y", "z", "nx", "ny", "nz"};
int slot(Role r) { return static_cast<int>(r) - 1; }

struct PlyProperty {
  std::string name;
  std::string type_name;  // as written, for messages
  PlyType type = PlyType::float32;
  bool is_list = false;
  PlyType count_type = PlyType::uint8;
  std::string count_type_name;
  Role role = Role::skip;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t line = 0;
  bool used = false;  // some property has a role
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;
  std::size_t body_line = 0;
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
};

PlyProperty parse_property(TextScanner& in) {
  PlyProperty p;
  std::string_view t = in.token_on_line();
  if (t == "list") {
    p.is_list = true;
    const std::string_view ct = in.token_on_line();
    if (!type_named(ct, p.count_type) || is_float(p.count_type))
      in.fail("list count type " + quote(ct) +
              " is not an integer type; expected uchar, ushort, uint, char, short "
              "or int");
    p.count_type_name = std::string(ct);
    t = in.token_on_line();
  }
  if (!type_named(t, p.type))
    in.fail("unknown property type " + quote(t) + "; expected char, uchar, short, ushort, int, uint, float or double");
  p.type_name = std::string(t);
  p.name = std::string(in.token_on_line());
  if (p.name.empty()) in.fail("the property has no name; expected 'property <type> <name>'");
  if (in.line_has_more()) in.fail("unexpected " + quote(in.token_on_line()) + " after the property name");
  return p;
}

PlyHeader parse_header(std::string_view content, const std::string& source) {
  TextScanner in(content, source, TextScanner::kNoComment);
  PlyHeader h;
  if (!in.advance_to_content()) throw MeshError(source + ": the file is empty (expected a PLY header)");
  if (in.token_on_line() != "ply") in.fail("not a PLY file: it does not start with 'ply'");
  in.rest_of_line();
  bool have_format = false;
  for (;;) {
    if (!in.advance_to_content()) in.fail("the header has no 'end_header' line; the file is truncated");
    const std::string_view key = in.token_on_line();
    if (key == "end_header") {
      in.rest_of_line();
      // The body starts right after this line's end.
      std::size_t p = in.position();
      if (p < content.size() && content[p] == '\n') ++p;
      h.body_offset = p;
      h.body_line = in.line() + 1;
      break;
    }
    if (key == "comment" || key == "obj_info") {
      in.rest_of_line();
    } else if (key == "format") {
      if (have_format) in.fail("a second 'format' line; a PLY header has one");
      const std::string_view f = in.token_on_line();
      if (f == "ascii")
        h.format = PlyFormat::ascii;
      else if (f == "binary_little_endian")
        h.format = PlyFormat::binary_le;
      else if (f == "binary_big_endian")
        h.format = PlyFormat::binary_be;
      else
        in.fail("unknown PLY format " + quote(f) + "; expected ascii, binary_little_endian or binary_big_endian");
      in.rest_of_line();
      have_format = true;
    } else if (key == "element") {
      PlyElement e;
      e.line = in.line();
      e.name = std::string(in.token_on_line());
      const std::string_view c = in.token_on_line();
      if (e.name.empty() || !parse_unsigned(c, e.count)) in.fail("bad element line; expected 'element <name> <count>'");
      if (in.line_has_more()) in.fail("unexpected " + quote(in.token_on_line()) + " after the element count");
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) in.fail("'property' before any 'element'");
      h.elements.back().properties.push_back(parse_property(in));
    } else {
      in.fail("unknown PLY header keyword " + quote(key));
    }
  }
  if (!have_format) throw MeshError(source + ": the PLY header has no 'format' line");
  return h;
}

std::string element_at(const PlyElement& e, const std::string& source) {
  return source + ":" + std::to_string(e.line) + ": element '" + e.name + "'";
}

// x y z (and nx ny nz for point clouds): each once, each a number.
void assign_vertex_roles(PlyElement& e, bool normals, const std::string& source) {
  const std::string where = element_at(e, source);
  const int wanted = normals ? 6 : 3;
  bool seen[6] = {};
  for (PlyProperty& p : e.properties)
    for (int s = 0; s < wanted; ++s)
      if (p.name == kSlotNames[s]) {
        if (seen[s]) throw MeshError(where + ": property '" + p.name + "' is declared twice");
        if (p.is_list) throw MeshError(where + ": property '" + p.name + "' is a list; expected a number");
        seen[s] = true;
        p.role = static_cast<Role>(s + 1);
      }
  for (int s = 0; s < wanted; ++s)
    if (!seen[s])
      throw MeshError(where + " has no '" + kSlotNames[s] + "' property" +
                      (normals ? "; a point cloud for `from-points` needs x y z nx ny nz (a normal per point)"
                               : "; a PLY mesh needs x, y and z on its vertices"));
  e.used = true;
}

void assign_face_roles(PlyElement& e, const std::string& source) {
  const std::string where = element_at(e, source);
  PlyProperty* indices = nullptr;
  for (PlyProperty& p : e.properties)
    if (p.name == "vertex_indices" || p.name == "vertex_index") {
      if (indices)
        throw MeshError(where + ": '" + indices->name + "' and '" + p.name +
                        "' both name the face's vertices; "
                        "keep one");
      indices = &p;
    }
  if (!indices || !indices->is_list) throw MeshError(where + " has no list property 'vertex_indices'");
  if (is_float(indices->type))
    throw MeshError(where + ": '" + indices->name + "' holds floating-point values; expected integers");
  indices->role = Role::indices;
  e.used = true;
}

// Which elements and properties the soup takes; refuses headers without them.
void assign_roles(PlyHeader& h, PlyRead what, const std::string& source) {
  const bool points = what == PlyRead::oriented_points;
  PlyElement* vertex = nullptr;
  PlyElement* face = nullptr;
  for (PlyElement& e : h.elements) {
    if (e.name != "vertex" && e.name != "face") continue;
    PlyElement*& first = e.name == "vertex" ? vertex : face;
    if (first)
      throw MeshError(element_at(e, source) + " is declared twice (first on line " + std::to_string(first->line) + ")");
    first = &e;
  }
  if (!vertex) throw MeshError(source + ": the PLY header declares no 'vertex' element");
  if (vertex->count > UINT32_MAX)
    throw MeshError(element_at(*vertex, source) + ": " + std::to_string(vertex->count) +
                    " vertices exceed the "
                    "2^32 - 1 that sfx can index");
  assign_vertex_roles(*vertex, points, source);
  if (points) {
    if (vertex->count == 0) throw MeshError(element_at(*vertex, source) + " is empty: the point cloud has no points");
    if (face && face->count != 0)
      throw MeshError(element_at(*face, source) + " with " + std::to_string(face->count) +
                      " entries: a point cloud "
                      "has only vertices (a PLY with faces is a mesh: load it without `from-points`)");
    face = nullptr;
  } else {
    if (!face)
      throw MeshError(source +
                      ": the PLY header declares no 'face' element (a point cloud is not a mesh; with "
                      "normals it can be reconstructed by the `from-points` preprocess step)");
    assign_face_roles(*face, source);
  }
  h.vertex = vertex;
  h.face = face;
}

std::string record_name(const PlyElement& e, std::uint64_t i) { return e.name + " " + std::to_string(i); }

std::string index_out_of_range(const std::string& index, const PlyElement& vertices) {
  return "vertex index " + index + " is out of range: the header declares " + std::to_string(vertices.count) +
         " vertices (line " + std::to_string(vertices.line) + "), so indices run from 0 to " +
         std::to_string(vertices.count == 0 ? 0 : vertices.count - 1);
}

std::string range_of(PlyType t) {
  const PlyTypeInfo& i = info(t);
  auto integer = [](double v) { return std::to_string(static_cast<long long>(v)); };
  return std::string(i.name) + " (" + integer(i.min) + " to " + integer(i.max) + ")";
}

// What one record gives the soup.
struct Record {
  double values[6] = {};  // by slot: x y z nx ny nz
  std::vector<VertexId> indices;
};

// Room for what element `e` gives the soup, once its count is known to fit in the file.
void reserve(const PlyHeader& h, const PlyElement& e, PolygonSoup& soup, bool normals, bool lines) {
  const auto n = static_cast<std::size_t>(e.count);
  if (&e == h.vertex) {
    soup.vertices.reserve(n);
    if (normals) soup.normals.reserve(n);
    if (lines) soup.vertex_lines.reserve(n);
  } else if (&e == h.face) {
    soup.faces.reserve(n);
    if (lines) soup.face_lines.reserve(n);
  }
}

void store(const PlyHeader& h, const PlyElement& e, const Record& r, PolygonSoup& soup, bool normals) {
  if (&e == h.vertex) {
    soup.vertices.push_back({r.values[0], r.values[1], r.values[2]});
    if (normals) soup.normals.push_back({r.values[3], r.values[4], r.values[5]});
  } else if (&e == h.face) {
    soup.faces.emplace_back(r.indices.begin(), r.indices.end());
  }
}

// ---- ascii: one element per line, every token checked against its declared type ----

class AsciiBody {
 public:
  AsciiBody(std::string_view content, const PlyHeader& h, const std::string& source, PolygonSoup& soup, bool normals)
      : in_(content.substr(h.body_offset), source, TextScanner::kNoComment),
        h_(h),
        source_(source),
        soup_(soup),
        normals_(normals),
        line0_(h.body_line - 1) {}

  void read() {
    const std::size_t available = in_.rest().size();
    // "0 0 0\n": each value needs at least two bytes.
    for (const PlyElement& e : h_.elements)
      check_declared_count(e.count, 2 * std::max<std::size_t>(1, e.properties.size()), available,
                           (e.name + " elements").c_str(), source_ + ":" + std::to_string(e.line));
    for (const PlyElement& e : h_.elements) {
      reserve(h_, e, soup_, normals_, true);
      for (std::uint64_t i = 0; i < e.count; ++i) read_record(e, i);
    }
    if (in_.advance_to_content())
      fail("unexpected data " + quote(in_.token_on_line()) +
           " after the last element; the header counts do not "
           "match the body");
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw MeshError(source_ + ":" + std::to_string(line0_ + in_.line()) + ": " + what);
  }

  void read_record(const PlyElement& e, std::uint64_t i) {
    if (!in_.advance_to_content())
      fail("the file ends after " + std::to_string(i) + " of the " + std::to_string(e.count) + " " + e.name +
           " elements declared on line " + std::to_string(e.line) +
           "; the file is truncated or the header count is wrong");
    record_.indices.clear();
    for (const PlyProperty& p : e.properties) {
      if (!p.is_list) {
        const double v = value(next_token(e, i, p), p, e, i);
        if (p.role != Role::skip) record_.values[slot(p.role)] = v;
        continue;
      }
      const std::string_view t = next_token(e, i, p);
      std::uint64_t n = 0;
      if (!parse_unsigned(t, n))
        fail(record_name(e, i) + ": the list length " + quote(t) + " of '" + p.name +
             "' is not a non-negative integer");
      if (static_cast<double>(n) > info(p.count_type).max)
        fail(record_name(e, i) + ": the list length " + std::string(t) + " of '" + p.name +
             "' is out of the range of its type " + range_of(p.count_type));
      for (std::uint64_t k = 0; k < n; ++k) {
        const std::string_view v = next_token(e, i, p);
        if (p.role == Role::indices)
          record_.indices.push_back(index(v, p, e, i));
        else
          value(v, p, e, i);
      }
    }
    if (in_.line_has_more())
      fail(record_name(e, i) + ": unexpected " + quote(in_.token_on_line()) +
           " after the declared properties; the line is garbled or the header is wrong");
    if (!e.used) return;
    store(h_, e, record_, soup_, normals_);
    (&e == h_.vertex ? soup_.vertex_lines : soup_.face_lines).push_back(line0_ + in_.line());
  }

  std::string_view next_token(const PlyElement& e, std::uint64_t i, const PlyProperty& p) {
    const std::string_view t = in_.token_on_line();
    if (t.empty()) fail(record_name(e, i) + ": the line ends before property '" + p.name + "' is complete");
    return t;
  }

  // The token as a value of the property's type; coordinates and normals must be finite.
  double value(std::string_view t, const PlyProperty& p, const PlyElement& e, std::uint64_t i) const {
    const PlyType type = p.type;
    // The message is built only on failure (this runs for every token).
    auto what = [&] { return record_name(e, i) + ": " + quote(t) + " (property '" + p.name + "')"; };
    double v = 0;
    if (type == PlyType::float32) {
      if (!parse_float32(t, v)) {
        if (!parse_double(t, v)) fail(what() + not_a_double(t));
        fail(what() + " is beyond the range of a float (about 3.4e38); declare the property as double");
      }
    } else if (!parse_double(t, v)) {
      fail(what() + not_a_double(t));
    } else if (!is_float(type)) {
      if (v != std::floor(v)) fail(what() + " is not an integer");
      if (v < info(type).min || v > info(type).max) fail(what() + " is out of the range of its type " + range_of(type));
    }
    if (p.role != Role::skip && !std::isfinite(v))
      fail(what() + " is not a finite number; vertex coordinates and normals must be finite");
    return v;
  }

  // A float property holds the float nearest to its text, as a binary file would; false when the
  // text is no number or beyond float range (values below it round to zero).
  static bool parse_float32(std::string_view t, double& out) {
    std::string_view s = t;
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    float f = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), f);
    if (r.ec == std::errc() && r.ptr == s.data() + s.size()) {
      out = f;
      return true;
    }
    double d = 0;
    if (!parse_double(t, d) || !(std::fabs(d) < 1)) return false;
    out = static_cast<float>(d);
    return true;
  }

  VertexId index(std::string_view t, const PlyProperty& p, const PlyElement& e, std::uint64_t i) const {
    std::uint64_t u = 0;
    if (!parse_unsigned(t, u)) {
      // Slow path: 3.0 is an index too; everything else gets its own message.
      double v = 0;
      if (!parse_double(t, v))
        fail(record_name(e, i) + ": " + quote(t) + " (property '" + p.name + "')" + not_a_double(t));
      if (!std::isfinite(v) || v != std::floor(v))
        fail(record_name(e, i) + ": vertex index " + quote(t) + " is not an integer");
      if (v < 0) fail(record_name(e, i) + ": vertex index " + std::string(t) + " is negative; PLY indices are 0-based");
      if (!(v < static_cast<double>(h_.vertex->count)))
        fail(record_name(e, i) + ": " + index_out_of_range(std::string(t), *h_.vertex));
      u = static_cast<std::uint64_t>(v);
    }
    if (u >= h_.vertex->count) fail(record_name(e, i) + ": " + index_out_of_range(std::string(t), *h_.vertex));
    if (static_cast<double>(u) > info(p.type).max)
      fail(record_name(e, i) + ": vertex index " + std::string(t) + " is out of the range of its type " +
           range_of(p.type));
    return static_cast<VertexId>(u);
  }

  TextScanner in_;
  const PlyHeader& h_;
  const std::string& source_;
  PolygonSoup& soup_;
  bool normals_;
  std::size_t line0_;  // line numbers continue from the header
  Record record_;
};

// ---- binary: the byte layout must match the header exactly ----

class BinaryBody {
 public:
  BinaryBody(std::string_view content, const PlyHeader& h, const std::string& source, PolygonSoup& soup, bool normals)
      : bytes_(reinterpret_cast<const unsigned char*>(content.data())),
        end_(content.size()),
        pos_(h.body_offset),
        big_(h.format == PlyFormat::binary_be),
        h_(h),
        source_(source),
        soup_(soup),
        normals_(normals) {}

  void read() {
    for (const PlyElement& e : h_.elements) {
      std::size_t min_record = 0;
      bool fixed = true;
      for (const PlyProperty& p : e.properties) {
        min_record += static_cast<std::size_t>(p.is_list ? info(p.count_type).size : info(p.type).size);
        fixed = fixed && !p.is_list;
      }
      check_declared_count(e.count, std::max<std::size_t>(1, min_record), end_ - pos_, (e.name + " elements").c_str(),
                           source_ + ":" + std::to_string(e.line));
      reserve(h_, e, soup_, normals_, false);
      if (!e.used && fixed) {
        pos_ += static_cast<std::size_t>(e.count) * min_record;  // fits: checked just above
        continue;
      }
      for (std::uint64_t i = 0; i < e.count; ++i) read_record(e, i);
    }
    if (pos_ != end_)
      throw MeshError(source_ + ": " + std::to_string(end_ - pos_) +
                      " bytes follow the last element; the header "
                      "counts do not match the body");
  }

 private:
  std::string at(const PlyElement& e, std::uint64_t i, std::size_t byte) const {
    return source_ + ": " + record_name(e, i) + " (byte " + std::to_string(byte) + ")";
  }

  void need(std::uint64_t n, int size, const PlyElement& e, std::uint64_t i) const {
    if ((end_ - pos_) / static_cast<std::size_t>(size) < n)
      throw MeshError(source_ + ": the file ends inside " + record_name(e, i) + " (byte " + std::to_string(pos_) +
                      "); the file is truncated or the header count is wrong");
  }

  // The raw bits of the value at pos_, in the machine's order.
  std::uint64_t bits(int size) const {
    std::uint64_t v = 0;
    const unsigned char* p = bytes_ + pos_;
    for (int b = 0; b < size; ++b) v |= std::uint64_t(p[big_ ? size - 1 - b : b]) << (8 * b);
    return v;
  }

  static std::int64_t as_integer(std::uint64_t v, PlyType t) {
    const int size = info(t).size;
    if (is_signed(t) && (v >> (8 * size - 1)) != 0)
      return static_cast<std::int64_t>(v) - (std::int64_t(1) << (8 * size));
    return static_cast<std::int64_t>(v);
  }

  static double as_double(std::uint64_t v, PlyType t) {
    if (t == PlyType::float32) {
      const auto u = static_cast<std::uint32_t>(v);
      float f;
      std::memcpy(&f, &u, sizeof f);
      return f;
    }
    if (t == PlyType::float64) {
      double d;
      std::memcpy(&d, &v, sizeof d);
      return d;
    }
    return static_cast<double>(as_integer(v, t));
  }

  void read_record(const PlyElement& e, std::uint64_t i) {
    record_.indices.clear();
    for (const PlyProperty& p : e.properties) {
      const int size = info(p.type).size;
      if (!p.is_list) {
        need(1, size, e, i);
        if (p.role != Role::skip) {
          const double v = as_double(bits(size), p.type);
          if (!std::isfinite(v))
            throw MeshError(at(e, i, pos_) + ": property '" + p.name + "' is not a finite number (" +
                            std::to_string(v) + "); vertex coordinates and normals must be finite");
          record_.values[slot(p.role)] = v;
        }
        pos_ += static_cast<std::size_t>(size);
        continue;
      }
      const int count_size = info(p.count_type).size;
      need(1, count_size, e, i);
      const std::int64_t n = as_integer(bits(count_size), p.count_type);
      if (n < 0)
        throw MeshError(at(e, i, pos_) + ": the list length " + std::to_string(n) + " of '" + p.name + "' is negative");
      pos_ += static_cast<std::size_t>(count_size);
      need(static_cast<std::uint64_t>(n), size, e, i);
      if (p.role == Role::indices)
        read_indices(static_cast<std::size_t>(n), p, e, i);
      else
        pos_ += static_cast<std::size_t>(n) * static_cast<std::size_t>(size);
    }
    if (e.used) store(h_, e, record_, soup_, normals_);
  }

  void read_indices(std::size_t n, const PlyProperty& p, const PlyElement& e, std::uint64_t i) {
    const int size = info(p.type).size;
    for (std::size_t k = 0; k < n; ++k, pos_ += static_cast<std::size_t>(size)) {
      const std::int64_t v = as_integer(bits(size), p.type);
      if (v < 0)
        throw MeshError(at(e, i, pos_) + ": vertex index " + std::to_string(v) +
                        " is negative; PLY indices are "
                        "0-based");
      if (static_cast<std::uint64_t>(v) >= h_.vertex->count)
        throw MeshError(at(e, i, pos_) + ": " + index_out_of_range(std::to_string(v), *h_.vertex));
      record_.indices.push_back(static_cast<VertexId>(v));
    }
  }

  const unsigned char* bytes_;
  std::size_t end_;
  std::size_t pos_;
  bool big_;
  const PlyHeader& h_;
  const std::string& source_;
  PolygonSoup& soup_;
  bool normals_;
  Record record_;
};

}  // namespace

PolygonSoup parse_ply(std::string_view content, const std::string& source, const ReadLimits& limits, PlyRead what) {
  PlyHeader header = parse_header(content, source);
  assign_roles(header, what, source);
  for (const PlyElement* e : {header.vertex, header.face})
    if (e) check_limit(e->count, limits, e == header.vertex, source, e->line, "the header declares");
  const bool normals = what == PlyRead::oriented_points;
  PolygonSoup soup;
  soup.source = source;
  if (header.format == PlyFormat::ascii)
    AsciiBody(content, header, source, soup, normals).read();
  else
    BinaryBody(content, header, source, soup, normals).read();
  return soup;
}

}  // namespace sfx::detail
