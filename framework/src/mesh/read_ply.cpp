// PLY through OpenMesh's reader with an importer that captures the raw polygon soup (OpenMesh's
// own mesh kernels would refuse or alter "complex" faces before validation could see them).
// OpenMesh's reader does not notice a truncated body, garbage tokens (they silently become 0) or
// a wrong element count, so a strict structural pass over header and body runs first.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <OpenMesh/Core/IO/Options.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/IO/reader/PLYReader.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "readers.hpp"
#include "text_scanner.hpp"

namespace sfx::detail {
namespace {

enum class PlyFormat { ascii, binary_le, binary_be };

struct PlyProperty {
  std::string name;
  std::string type_name;        // as written, for the canonical header
  std::string count_type_name;  // lists only
  int size = 0;             // bytes of the value type
  bool is_float = false;
  bool is_signed = false;
  bool is_list = false;
  int count_size = 0;       // bytes of the list count type
  bool count_signed = false;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t line = 0;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;
  std::size_t body_line = 0;
};

bool scalar_type(std::string_view t, PlyProperty& p) {
  struct Type { const char* a; const char* b; int size; bool is_float; bool is_signed; };
  static const Type types[] = {{"char", "int8", 1, false, true},     {"uchar", "uint8", 1, false, false},
                               {"short", "int16", 2, false, true},   {"ushort", "uint16", 2, false, false},
                               {"int", "int32", 4, false, true},     {"uint", "uint32", 4, false, false},
                               {"float", "float32", 4, true, true},  {"double", "float64", 8, true, true}};
  for (const Type& ty : types)
    if (t == ty.a || t == ty.b) {
      p.size = ty.size;
      p.is_float = ty.is_float;
      p.is_signed = ty.is_signed;
      return true;
    }
  return false;
}

PlyHeader parse_header(const std::string& content, const std::string& source) {
  TextScanner in(content, source, '\0');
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
      const std::string_view f = in.token_on_line();
      if (f == "ascii") h.format = PlyFormat::ascii;
      else if (f == "binary_little_endian") h.format = PlyFormat::binary_le;
      else if (f == "binary_big_endian") h.format = PlyFormat::binary_be;
      else in.fail("unknown PLY format " + quote(f) + "; expected ascii, binary_little_endian or binary_big_endian");
      in.rest_of_line();
      have_format = true;
    } else if (key == "element") {
      PlyElement e;
      e.line = in.line();
      e.name = std::string(in.token_on_line());
      const std::string_view c = in.token_on_line();
      if (e.name.empty() || !parse_unsigned(c, e.count))
        in.fail("bad element line; expected 'element <name> <count>'");
      if (in.line_has_more()) in.fail("unexpected " + quote(in.token_on_line()) + " after the element count");
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) in.fail("'property' before any 'element'");
      PlyProperty p;
      std::string_view t = in.token_on_line();
      if (t == "list") {
        p.is_list = true;
        PlyProperty count;
        const std::string_view ct = in.token_on_line();
        if (!scalar_type(ct, count) || count.is_float)
          in.fail("list count type " + quote(ct) + " is not an integer type");
        p.count_type_name = std::string(ct);
        p.count_size = count.size;
        p.count_signed = count.is_signed;
        t = in.token_on_line();
      }
      if (!scalar_type(t, p)) in.fail("unknown property type " + quote(t));
      p.type_name = std::string(t);
      p.name = std::string(in.token_on_line());
      if (p.name.empty()) in.fail("the property has no name");
      if (in.line_has_more()) in.fail("unexpected " + quote(in.token_on_line()) + " after the property name");
      h.elements.back().properties.push_back(std::move(p));
    } else {
      in.fail("unknown PLY header keyword " + quote(key));
    }
  }
  if (!have_format) throw MeshError(source + ": the PLY header has no 'format' line");
  return h;
}

const PlyProperty* find_property(const PlyElement& e, std::initializer_list<const char*> names) {
  for (const PlyProperty& p : e.properties)
    for (const char* n : names)
      if (p.name == n) return &p;
  return nullptr;
}

// The element roles OpenMesh understands; refuse the layouts its reader accepts but misreads
// (each was checked against OpenMesh 9.0: the data comes back shifted, without an error).
void check_layout(const PlyHeader& h, const std::string& source) {
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  for (const PlyElement& e : h.elements) {
    const std::string where = source + ":" + std::to_string(e.line) + ": element '" + e.name + "'";
    for (const PlyProperty& p : e.properties)
      if (p.is_list && p.count_type_name != "uchar" && p.count_type_name != "uint8" && p.count_type_name != "uint16" &&
          p.count_type_name != "int")
        throw MeshError(where + ": the list count type '" + p.count_type_name + "' of '" + p.name +
                        "' is not supported by OpenMesh's PLY reader; use uchar, uint8, uint16 or int");
    if ((e.name == "vertex" && vertex) || (e.name == "face" && face))
      throw MeshError(where + " is declared twice");
    if (e.name == "vertex") {
      vertex = &e;
      for (const char* c : {"x", "y", "z"}) {
        const PlyProperty* p = find_property(e, {c});
        if (!p) throw MeshError(where + " has no '" + c + "' property");
        if (p->is_list) throw MeshError(where + ": property '" + c + "' is a list; expected a number");
      }
      for (const PlyProperty& p : e.properties)
        if (p.is_list) throw MeshError(where + ": list property '" + p.name + "' on vertices is not supported");
    } else if (e.name == "face") {
      face = &e;
      const PlyProperty* p = find_property(e, {"vertex_indices", "vertex_index"});
      if (!p || !p->is_list) throw MeshError(where + " has no list property 'vertex_indices'");
      if (p->is_float) throw MeshError(where + ": 'vertex_indices' holds floating-point values; expected integers");
      if (p != &e.properties.front())
        throw MeshError(where + ": property '" + e.properties.front().name + "' is declared before '" + p->name +
                        "'; OpenMesh's PLY reader misreads that layout, so declare '" + p->name + "' first");
      for (const PlyProperty& q : e.properties)
        if (q.is_list && &q != p)
          throw MeshError(where + ": a second list property '" + q.name + "' is not supported (OpenMesh's PLY "
                          "reader misreads it); only 'vertex_indices' may be a list");
    } else if (!(vertex && face)) {
      // OpenMesh stops after the faces; extra elements before that must be skippable.
      for (const PlyProperty& p : e.properties)
        if (p.is_list)
          throw MeshError(where + ": list property '" + p.name + "' on an element before the vertices and faces "
                          "is not supported");
    }
  }
  if (!vertex) throw MeshError(source + ": the PLY header declares no 'vertex' element");
  if (!face) throw MeshError(source + ": the PLY header declares no 'face' element (a point cloud is not a mesh)");
}

// The header rebuilt from what was parsed: OpenMesh's own header parser is token based and, for
// binary files, seeks a fixed 12 bytes past the last property, so stray spaces or comments in an
// otherwise valid header would make it read the body from the wrong offset.
std::string canonical_header(const PlyHeader& h) {
  std::string s = "ply\nformat ";
  s += h.format == PlyFormat::ascii ? "ascii" : h.format == PlyFormat::binary_le ? "binary_little_endian"
                                                                                   : "binary_big_endian";
  s += " 1.0\n";
  for (const PlyElement& e : h.elements) {
    s += "element " + e.name + " " + std::to_string(e.count) + "\n";
    for (const PlyProperty& p : e.properties)
      s += p.is_list ? "property list " + p.count_type_name + " " + p.type_name + " " + p.name + "\n"
                     : "property " + p.type_name + " " + p.name + "\n";
  }
  return s + "end_header\n";
}

std::string record_name(const PlyElement& e, std::uint64_t i) { return e.name + " " + std::to_string(i); }

bool is_index_list(const PlyElement& e, const PlyProperty& p) {
  return e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index");
}

// Indices are checked here, where the line or byte is known: OpenMesh reads them into an int, so
// one beyond 2^31 would reach the validation as another number, and in ASCII it also derails the
// rest of the line.
struct VertexCount {
  std::uint64_t count = 0;
  std::size_t line = 0;
};

VertexCount declared_vertices(const PlyHeader& h) {
  for (const PlyElement& e : h.elements)
    if (e.name == "vertex") return {e.count, e.line};
  return {};
}

std::string index_out_of_range(const std::string& index, const VertexCount& vertices) {
  return "vertex index " + index + " is out of range: the header declares " + std::to_string(vertices.count) +
         " vertices (line " + std::to_string(vertices.line) + "), so indices run from 0 to " +
         std::to_string(vertices.count == 0 ? 0 : vertices.count - 1);
}

void check_ascii_body(const std::string& content, const PlyHeader& h, const std::string& source) {
  TextScanner in(std::string_view(content).substr(h.body_offset), source, '\0');
  // Line numbers continue from the header.
  const std::size_t line0 = h.body_line - 1;
  auto fail = [&](const std::string& what) -> void {
    throw MeshError(source + ":" + std::to_string(line0 + in.line()) + ": " + what);
  };
  const std::size_t available = content.size() - h.body_offset;
  const VertexCount vertices = declared_vertices(h);
  for (const PlyElement& e : h.elements)
    check_declared_count(e.count, 2 * std::max<std::size_t>(1, e.properties.size()), available,
                         (e.name + " elements").c_str(), source + ":" + std::to_string(e.line));
  for (const PlyElement& e : h.elements) {
    for (std::uint64_t i = 0; i < e.count; ++i) {
      if (!in.advance_to_content())
        fail("the file ends after " + std::to_string(i) + " of the " + std::to_string(e.count) + " " + e.name +
             " elements declared on line " + std::to_string(e.line) +
             "; the file is truncated or the header count is wrong");
      for (const PlyProperty& p : e.properties) {
        std::uint64_t n = 1;
        if (p.is_list) {
          const std::string_view t = in.token_on_line();
          if (!parse_unsigned(t, n))
            fail(record_name(e, i) + ": the list length " + quote(t) + " of '" + p.name +
                 "' is not a non-negative integer");
        }
        const bool index = is_index_list(e, p);
        for (std::uint64_t k = 0; k < n; ++k) {
          const std::string_view t = in.token_on_line();
          if (t.empty()) fail(record_name(e, i) + ": the line ends before property '" + p.name + "' is complete");
          double value;
          if (!parse_double(t, value))
            fail(record_name(e, i) + ": " + quote(t) + " (property '" + p.name + "')" + not_a_double(t));
          if (!std::isfinite(value))
            fail(record_name(e, i) + ": " + quote(t) + " (property '" + p.name +
                 "') is not a finite number; OpenMesh's PLY reader cannot read it");
          if (!p.is_float && value != std::floor(value))
            fail(record_name(e, i) + ": " + quote(t) + " (property '" + p.name + "') is not an integer");
          if (index && value < 0)
            fail(record_name(e, i) + ": vertex index " + std::string(t) + " is negative; PLY indices are 0-based");
          if (index && !(value < static_cast<double>(vertices.count)))
            fail(record_name(e, i) + ": " + index_out_of_range(std::string(t), vertices));
        }
      }
      if (in.line_has_more())
        fail(record_name(e, i) + ": unexpected " + quote(in.token_on_line()) +
             " after the declared properties; the line is garbled or the header is wrong");
    }
  }
  if (in.advance_to_content())
    fail("unexpected data " + quote(in.token_on_line()) + " after the last element; the header counts do not match "
         "the body");
}

std::uint64_t read_count(const unsigned char* p, int size, bool is_signed, bool big_endian, bool& negative) {
  std::uint64_t v = 0;
  for (int b = 0; b < size; ++b) v |= std::uint64_t(p[big_endian ? size - 1 - b : b]) << (8 * b);
  negative = is_signed && size < 8 && (v >> (8 * size - 1)) != 0;
  return v;
}

void check_binary_body(const std::string& content, const PlyHeader& h, const std::string& source) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(content.data());
  const std::size_t end = content.size();
  const bool big = h.format == PlyFormat::binary_be;
  const VertexCount vertices = declared_vertices(h);
  std::size_t pos = h.body_offset;
  for (const PlyElement& e : h.elements) {
    std::size_t min_record = 0;
    for (const PlyProperty& p : e.properties) min_record += p.is_list ? p.count_size : p.size;
    check_declared_count(e.count, std::max<std::size_t>(1, min_record), end - pos, (e.name + " elements").c_str(),
                         source + ":" + std::to_string(e.line));
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (const PlyProperty& p : e.properties) {
        std::uint64_t n = 1;
        if (p.is_list) {
          if (end - pos < static_cast<std::size_t>(p.count_size))
            throw MeshError(source + ": the file ends inside " + record_name(e, i) + " (byte " + std::to_string(pos) +
                            "); the file is truncated or the header count is wrong");
          bool negative = false;
          n = read_count(bytes + pos, p.count_size, p.count_signed, big, negative);
          if (negative)
            throw MeshError(source + ": " + record_name(e, i) + " has a negative list length for '" + p.name + "'");
          pos += p.count_size;
        }
        if ((end - pos) / p.size < n)
          throw MeshError(source + ": the file ends inside " + record_name(e, i) + " (byte " + std::to_string(pos) +
                          "); the file is truncated or the header count is wrong");
        if (is_index_list(e, p) && !p.is_float)
          for (std::uint64_t k = 0; k < n; ++k) {
            const std::size_t at = pos + static_cast<std::size_t>(k) * p.size;
            bool negative = false;
            const std::uint64_t v = read_count(bytes + at, p.size, p.is_signed, big, negative);
            if (negative)
              throw MeshError(source + ": " + record_name(e, i) + " (byte " + std::to_string(at) +
                              "): a vertex index is negative; PLY indices are 0-based");
            if (v >= vertices.count)
              throw MeshError(source + ": " + record_name(e, i) + " (byte " + std::to_string(at) +
                              "): " + index_out_of_range(std::to_string(v), vertices));
          }
        pos += static_cast<std::size_t>(n) * p.size;
      }
    }
  }
  if (pos != end)
    throw MeshError(source + ": " + std::to_string(end - pos) + " bytes follow the last element; the header "
                    "counts do not match the body");
}

// Captures what the reader reports, untouched; everything else is ignored.
class SoupImporter : public OpenMesh::IO::BaseImporter {
 public:
  explicit SoupImporter(PolygonSoup& soup) : soup_(soup) {}

  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& p) override {
    soup_.vertices.push_back({p[0], p[1], p[2]});
    return OpenMesh::VertexHandle(static_cast<int>(soup_.vertices.size() - 1));
  }
  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d& p) override {
    soup_.vertices.push_back({p[0], p[1], p[2]});
    return OpenMesh::VertexHandle(static_cast<int>(soup_.vertices.size() - 1));
  }
  OpenMesh::VertexHandle add_vertex() override { return add_vertex(OpenMesh::Vec3d(0, 0, 0)); }
  void set_point(OpenMesh::VertexHandle vh, const OpenMesh::Vec3f& p) override {
    const auto i = static_cast<std::size_t>(vh.idx());
    if (i < soup_.vertices.size()) soup_.vertices[i] = {p[0], p[1], p[2]};
  }
  OpenMesh::FaceHandle add_face(const VHandles& indices) override {
    std::vector<VertexId> face;
    face.reserve(indices.size());
    // Handles hold the file's unsigned index in an int; the cast restores it.
    for (const auto& vh : indices) face.push_back(static_cast<VertexId>(static_cast<unsigned>(vh.idx())));
    soup_.faces.push_back(std::move(face));
    return OpenMesh::FaceHandle(static_cast<int>(soup_.faces.size() - 1));
  }
  std::size_t n_vertices() const override { return soup_.vertices.size(); }
  std::size_t n_faces() const override { return soup_.faces.size(); }
  std::size_t n_edges() const override { return 0; }

  OpenMesh::HalfedgeHandle add_edge(OpenMesh::VertexHandle, OpenMesh::VertexHandle) override { return OpenMesh::HalfedgeHandle(); }
  OpenMesh::FaceHandle add_face(OpenMesh::HalfedgeHandle) override { return OpenMesh::FaceHandle(); }
  void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle, const std::vector<OpenMesh::Vec2f>&) override {}
  void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle, const std::vector<OpenMesh::Vec3f>&) override {}
  void set_face_texindex(OpenMesh::FaceHandle, int) override {}
  void set_halfedge(OpenMesh::VertexHandle, OpenMesh::HalfedgeHandle) override {}
  void set_normal(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(OpenMesh::VertexHandle, const OpenMesh::Vec3d&) override {}
  void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4f&) override {}
  void set_texcoord(OpenMesh::VertexHandle, const OpenMesh::Vec2f&) override {}
  void set_status(OpenMesh::VertexHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_next(OpenMesh::HalfedgeHandle, OpenMesh::HalfedgeHandle) override {}
  void set_face(OpenMesh::HalfedgeHandle, OpenMesh::FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec2f&) override {}
  void set_texcoord(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec3f&) override {}
  void set_status(OpenMesh::HalfedgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f&) override {}
  void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3d&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4f&) override {}
  void set_status(OpenMesh::FaceHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  PolygonSoup& soup_;
};

}  // namespace

PolygonSoup parse_ply(const std::string& content, const std::string& source, const ReadLimits& limits) {
  const PlyHeader header = parse_header(content, source);
  check_layout(header, source);
  for (const PlyElement& e : header.elements)
    if (e.name == "vertex" || e.name == "face")
      check_limit(e.count, limits, e.name == "vertex", source, e.line, "the header declares");
  if (header.format == PlyFormat::ascii)
    check_ascii_body(content, header, source);
  else
    check_binary_body(content, header, source);

  PolygonSoup soup;
  soup.source = source;
  {
    // OpenMesh's reader is a singleton holding per-file state, and its messages go to a global
    // stream: one reader at a time, silenced (every failure is reported by sfx instead).
    static std::mutex reader_mutex;
    std::lock_guard<std::mutex> lock(reader_mutex);
    SoupImporter importer(soup);
    OpenMesh::IO::Options options;  // no attributes requested
    std::istringstream stream(canonical_header(header) + content.substr(header.body_offset),
                              std::ios::in | std::ios::binary);
    const bool err_enabled = omerr().is_enabled(), log_enabled = omlog().is_enabled();
    omerr().disable();
    omlog().disable();
    const bool ok = OpenMesh::IO::PLYReader().read(stream, importer, options);
    if (err_enabled) omerr().enable();
    if (log_enabled) omlog().enable();
    if (!ok) throw MeshError(source + ": OpenMesh's PLY reader could not read the file (the header is unsupported)");
  }
  for (const PlyElement& e : header.elements) {
    const std::size_t got = e.name == "vertex" ? soup.vertices.size() : e.name == "face" ? soup.faces.size() : 0;
    if ((e.name == "vertex" || e.name == "face") && got != e.count)
      throw MeshError(source + ": OpenMesh's PLY reader returned " + std::to_string(got) + " of the " +
                      std::to_string(e.count) + " " + e.name + " elements declared on line " + std::to_string(e.line));
  }
  return soup;
}

}  // namespace sfx::detail
