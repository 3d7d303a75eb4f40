// Strict ASCII OFF parser ([ST][C][N]OFF). Line based: a vertex or face must sit on one line, so
// a missing value, a stray token or a wrong header count is reported with its line instead of
// shifting every following number (which is what stream-based readers do).
#include <cstdint>
#include <string>

#include "readers.hpp"
#include "text_scanner.hpp"

namespace sfx::detail {

void check_declared_count(std::size_t declared, std::size_t min_bytes, std::size_t available, const char* what,
                          const std::string& where) {
  if (min_bytes != 0 && declared > available / min_bytes)
    throw MeshError(where + ": the header declares " + std::to_string(declared) + " " + what + " but only " +
                    std::to_string(available) +
                    " bytes follow, which cannot hold them; the file is "
                    "truncated or the header count is wrong");
}

ReadLimits read_limits(const MeshLoadOptions& options) {
  ReadLimits limits;
  limits.max_faces = options.max_faces;
  limits.max_vertices = options.max_faces > SIZE_MAX / 3 ? 0 : 3 * options.max_faces;
  return limits;
}

void check_limit(std::size_t count, const ReadLimits& limits, bool vertices, const std::string& source,
                 std::size_t line, const char* lead) {
  const std::size_t limit = vertices ? limits.max_vertices : limits.max_faces;
  if (limit == 0 || count <= limit) return;  // the message is built only on failure (called per element)
  const std::string where = line ? source + ":" + std::to_string(line) : source;
  const std::string within = "a mesh within the limit of " + std::to_string(limits.max_faces) +
                             " triangles (dataset.max_faces in an experiment)";
  throw MeshError(where + ": " + lead + " " + std::to_string(count) +
                  (vertices ? " vertices, more than the " + std::to_string(limit) + " that " + within +
                                  " can use (every vertex must be a corner of a triangle)"
                            : " faces, more than " + within + " can have (each face is at least one triangle)") +
                  "; simplify the mesh or raise the limit");
}

namespace {

// Optional per-element colour: nothing, a colour-map index, RGB or RGBA. Anything else is garbage.
template <class Name>
void skip_optional_colour(TextScanner& in, const Name& element) {
  std::size_t n = 0;
  while (in.line_has_more()) {
    const std::string_view t = in.token_on_line();
    double ignored;
    if (!parse_double(t, ignored))
      in.fail(element() + ": unexpected token " + quote(t) + " (expected only numbers on this line)");
    ++n;
  }
  if (n > 4)
    in.fail(element() + " has " + std::to_string(n) +
            " values after the expected ones; at most a colour "
            "(1, 3 or 4 values) may follow; the line is garbled or holds two elements");
}

// Which optional per-vertex values the header keyword announces.
struct OffLayout {
  bool st = false, colour = false, normals = false;
  int values() const { return 3 + (normals ? 3 : 0) + (st ? 2 : 0); }  // numbers before any colour
};

// The keyword line: [ST][C][N][4][n]OFF alone; the 4/n (homogeneous / n-dimensional) variants
// are not meshes in 3D.
OffLayout read_keyword(TextScanner& in) {
  const std::size_t header_line = in.line();
  const std::string_view keyword = in.token_on_line();
  std::string_view k = keyword;
  OffLayout layout;
  if (k.substr(0, 2) == "ST") {
    layout.st = true;
    k.remove_prefix(2);
  }
  if (!k.empty() && k.front() == 'C') {
    layout.colour = true;
    k.remove_prefix(1);
  }
  if (!k.empty() && k.front() == 'N') {
    layout.normals = true;
    k.remove_prefix(1);
  }
  if (k != "OFF") {
    if (k == "4OFF" || k == "nOFF")
      in.fail_at(header_line, "the " + std::string(keyword) +
                                  " variant (homogeneous or n-dimensional "
                                  "coordinates) is not supported; convert to plain 3D OFF");
    in.fail_at(header_line, "not an OFF file: the first token is " + quote(keyword) + ", expected 'OFF'");
  }
  if (in.line_has_more()) {
    const std::string_view t = in.token_on_line();
    if (t == "BINARY") in.fail_at(header_line, "binary OFF is not supported; convert the file to ASCII OFF");
    in.fail_at(header_line, "unexpected token " + quote(t) + " after " + std::string(keyword) +
                                "; the counts belong on the next line");
  }
  return layout;
}

struct OffCounts {
  std::size_t line = 0;  // of the counts, quoted when the body does not match them
  std::size_t vertices = 0, faces = 0;
};

// The counts line 'vertices faces [edges]', checked against the bytes that follow and the
// limits before anything is reserved.
OffCounts read_counts(TextScanner& in, const std::string& source, const ReadLimits& limits) {
  if (!in.advance_to_content()) in.fail("the file ends after the header; expected the counts 'vertices faces edges'");
  const std::size_t counts_line = in.line();
  std::uint64_t counts[3] = {0, 0, 0};
  int n_counts = 0;
  while (in.line_has_more()) {
    const std::string_view t = in.token_on_line();
    if (n_counts == 3 || !parse_unsigned(t, counts[n_counts]))
      in.fail_at(counts_line, "bad counts line: " + quote(t) +
                                  " is not a non-negative integer; "
                                  "expected 'vertices faces edges'");
    ++n_counts;
  }
  if (n_counts < 2) in.fail_at(counts_line, "the counts line must give the number of vertices and faces (and edges)");
  if (counts[0] > UINT32_MAX || counts[1] > UINT32_MAX)
    in.fail_at(counts_line, "the header counts exceed 2^32 - 1 elements");
  const std::size_t n_vertices = static_cast<std::size_t>(counts[0]);
  const std::size_t n_faces = static_cast<std::size_t>(counts[1]);
  const std::string where = source + ":" + std::to_string(counts_line);
  // "0 0 0\n" is the shortest vertex, "3 0 1 2\n" the shortest triangle.
  const std::size_t available = in.rest().size();
  check_declared_count(n_vertices, 6, available, "vertices", where);
  check_declared_count(n_faces, 4, available, "faces", where);
  check_declared_count(n_vertices * 6 + n_faces * 4, 1, available, "bytes of vertices and faces", where);
  check_limit(n_vertices, limits, true, source, counts_line, "the header declares");
  check_limit(n_faces, limits, false, source, counts_line, "the header declares");
  return {counts_line, n_vertices, n_faces};
}

// Moves to the next element; running out of lines means the header promised too many.
void advance_to_element(TextScanner& in, std::size_t i, std::size_t declared, const char* what,
                        std::size_t counts_line) {
  if (!in.advance_to_content())
    in.fail("the file ends after " + std::to_string(i) + " of the " + std::to_string(declared) + " " + what +
            " declared on line " + std::to_string(counts_line) +
            "; the file is truncated or the header count is wrong");
}

void read_vertices(TextScanner& in, const OffLayout& layout, const OffCounts& counts, PolygonSoup& soup) {
  const int values = layout.values();
  soup.vertices.reserve(counts.vertices);
  soup.vertex_lines.reserve(counts.vertices);
  for (std::size_t i = 0; i < counts.vertices; ++i) {
    advance_to_element(in, i, counts.vertices, "vertices", counts.line);
    auto element = [i] { return "vertex " + std::to_string(i); };
    double v[8];
    for (int c = 0; c < values; ++c) {
      const std::string_view t = in.token_on_line();
      if (t.empty())
        in.fail(element() + " has only " + std::to_string(c) + " of its " + std::to_string(values) +
                " values on this line");
      if (!parse_double(t, v[c])) in.fail(element() + ": " + quote(t) + not_a_double(t));
    }
    soup.vertex_lines.push_back(in.line());
    soup.vertices.push_back({v[0], v[1], v[2]});
    if (layout.colour || in.line_has_more()) skip_optional_colour(in, element);
  }
}

// One vertex index of a face: a non-negative integer that fits 32 bits.
template <class Name>
VertexId read_index(TextScanner& in, const Name& element, std::uint64_t k, std::uint64_t c) {
  const std::string_view it = in.token_on_line();
  if (it.empty())
    in.fail(element() + " declares " + std::to_string(k) + " vertices but only " + std::to_string(c) +
            " indices follow on this line");
  std::uint64_t idx = 0;
  if (!parse_unsigned(it, idx)) {
    std::int64_t negative = 0;
    if (parse_signed(it, negative))
      in.fail(element() + ": vertex index " + std::to_string(negative) +
              " is negative; OFF indices are 0-based and refer to the vertex list");
    in.fail(element() + ": vertex index " + quote(it) + " is not an integer");
  }
  if (idx > UINT32_MAX) in.fail(element() + ": vertex index " + std::to_string(idx) + " exceeds 2^32 - 1");
  return static_cast<VertexId>(idx);
}

void read_faces(TextScanner& in, const OffCounts& counts, PolygonSoup& soup) {
  soup.faces.reserve(counts.faces);
  soup.face_lines.reserve(counts.faces);
  for (std::size_t i = 0; i < counts.faces; ++i) {
    advance_to_element(in, i, counts.faces, "faces", counts.line);
    auto element = [i] { return "face " + std::to_string(i); };
    const std::string_view t = in.token_on_line();
    std::uint64_t k = 0;
    if (!parse_unsigned(t, k))
      in.fail(element() + ": the vertex count " + quote(t) + " is not a non-negative integer" +
              (i == 0 ? " (is the vertex count in the header too small?)" : ""));
    std::vector<VertexId> face;
    face.reserve(k < 16 ? static_cast<std::size_t>(k) : 16);
    for (std::uint64_t c = 0; c < k; ++c) face.push_back(read_index(in, element, k, c));
    soup.face_lines.push_back(in.line());
    soup.faces.push_back(std::move(face));
    if (in.line_has_more()) skip_optional_colour(in, element);
  }
}

}  // namespace

PolygonSoup parse_off(std::string_view content, const std::string& source, const ReadLimits& limits) {
  TextScanner in(content, source);
  PolygonSoup soup;
  soup.source = source;
  if (!in.advance_to_content()) throw MeshError(source + ": the file is empty (expected an OFF header)");
  const OffLayout layout = read_keyword(in);
  const OffCounts counts = read_counts(in, source, limits);
  read_vertices(in, layout, counts, soup);
  read_faces(in, counts, soup);
  if (in.advance_to_content())
    in.fail("unexpected data " + quote(in.token_on_line()) + " after the last of the " + std::to_string(counts.faces) +
            " faces declared on line " + std::to_string(counts.line) + "; the header counts do not match the body");
  return soup;
}

}  // namespace sfx::detail
