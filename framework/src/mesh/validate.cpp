// Mesh validation: every problem with a count, the first offending elements and a remedy.
// Edge-based checks sort the half-edges once (O(n log n)); vertex fans and components use
// union-find.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <string>

#include <sfx/mesh/mesh_io.hpp>

#include "core/union_find.hpp"
#include "readers.hpp"

namespace sfx {
namespace detail {

int unit_scale_exponent(const std::vector<Vec3>& vertices) {
  double m = 0;
  for (const Vec3& p : vertices) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return 0;
    m = std::max({m, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  }
  if (m == 0 || (m >= std::ldexp(1.0, -300) && m <= std::ldexp(1.0, 300))) return 0;
  int e = 0;
  std::frexp(m, &e);  // m = f 2^e, f in [0.5, 1)
  return -e;
}

const std::vector<Vec3>& at_unit_scale(const std::vector<Vec3>& vertices, std::vector<Vec3>& storage) {
  const int k = unit_scale_exponent(vertices);
  if (k == 0) return vertices;
  storage.resize(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v)
    storage[v] = {std::ldexp(vertices[v].x, k), std::ldexp(vertices[v].y, k), std::ldexp(vertices[v].z, k)};
  return storage;
}

}  // namespace detail

namespace {

using detail::UnionFind;

constexpr std::size_t kShown = 3;  // offending elements quoted per problem
// A face is degenerate when twice its area is below this fraction of its longest edge squared,
// i.e. its height is a rounding error relative to its size.
constexpr double kDegenerateRatio = 1e-12;

enum class ZeroAreaHint { repaired_on_load, repair_off, mesh };

// Faces in CSR form, whichever container they came from.
struct FaceTable {
  std::vector<std::size_t> offsets;  // size faces + 1
  std::vector<VertexId> indices;
  std::size_t size() const { return offsets.size() - 1; }
  std::size_t arity(std::size_t f) const { return offsets[f + 1] - offsets[f]; }
  const VertexId* begin(std::size_t f) const { return indices.data() + offsets[f]; }
};

struct Input {
  const std::vector<Vec3>& vertices;
  FaceTable faces;
  const std::vector<std::size_t>* vertex_lines;
  const std::vector<std::size_t>* face_lines;
  bool triangulate;
  ZeroAreaHint zero_area_hint;
};

std::string plural(std::size_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string face_name(const Input& in, std::size_t f) {
  std::string s = "face " + std::to_string(f);
  if (in.face_lines && f < in.face_lines->size()) s += " (line " + std::to_string((*in.face_lines)[f]) + ")";
  return s;
}

std::string vertex_name(const Input& in, std::size_t v) {
  std::string s = "vertex " + std::to_string(v);
  if (in.vertex_lines && v < in.vertex_lines->size()) s += " (line " + std::to_string((*in.vertex_lines)[v]) + ")";
  return s;
}

std::string join(const std::vector<std::string>& items, std::size_t total) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  if (total > items.size()) s += ", ...";
  return s;
}

// Collects the first few offending elements of one kind.
struct Tally {
  std::size_t count = 0;
  std::vector<std::string> first;
  template <class Describe>
  void add_lazy(Describe&& describe) {
    if (count++ < kShown) first.push_back(describe());
  }
  std::string firsts() const { return join(first, count); }
};

std::string format_vec(const Vec3& p) {
  std::ostringstream os;
  os.precision(9);
  os << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return os.str();
}

// Twice the area vector of a polygon (Newell), and its longest edge.
Vec3 newell(const std::vector<Vec3>& v, const VertexId* idx, std::size_t k, double& longest) {
  Vec3 n;
  longest = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const Vec3& a = v[idx[i]];
    const Vec3& b = v[idx[(i + 1) % k]];
    n += cross(a, b);
    longest = std::max(longest, distance(a, b));
  }
  return n;
}

struct HalfEdge {
  std::uint64_t key;  // (min vertex << 32) | max vertex
  std::uint32_t face;
  std::uint32_t corner;  // CSR position of the start vertex
  bool forward;          // start vertex is the smaller one
};

// Problems are listed in the order the checks run, so each check appends its own.
void report(MeshValidation& result, const char* kind, std::size_t count, std::string detail) {
  result.problems.push_back({kind, count, std::move(detail)});
}

// Marks vertices with a non-finite coordinate (they take no part in the area test) and reports them.
std::vector<char> check_coordinates(const Input& in, MeshValidation& result) {
  const std::size_t n = in.vertices.size();
  Tally non_finite;
  std::vector<char> finite(n, 1);
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3& p = in.vertices[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      finite[v] = 0;
      non_finite.add_lazy([&] { return vertex_name(in, v) + " = " + format_vec(p); });
    }
  }
  if (non_finite.count)
    report(result, "non-finite-coordinates", non_finite.count,
           plural(non_finite.count, "vertex has", "vertices have") +
               " non-finite coordinates (first: " + non_finite.firsts() + "); fix or remove them");
  return finite;
}

// What the per-face pass finds: which faces can take part in the topology checks, which
// vertices any face uses, and the offending faces of each kind.
struct FaceChecks {
  std::vector<char> usable;
  std::vector<char> referenced;
  Tally out_of_range, degenerate, zero_area, polygons;
};

// Whether a face of k >= 3 corners uses a vertex twice, and which; `scratch` is reused across
// faces so that polygons cost no allocation each.
bool repeated_vertex(const VertexId* idx, std::size_t k, std::vector<VertexId>& scratch, VertexId& repeated) {
  if (k == 3) {
    repeated = idx[0] == idx[1] || idx[0] == idx[2] ? idx[0] : idx[1];
    return idx[0] == idx[1] || idx[0] == idx[2] || idx[1] == idx[2];
  }
  scratch.assign(idx, idx + k);
  std::sort(scratch.begin(), scratch.end());
  const auto dup = std::adjacent_find(scratch.begin(), scratch.end());
  if (dup == scratch.end()) return false;
  repeated = *dup;
  return true;
}

// Per-face checks. Faces with bad indices or repeated vertices take no part in the topology.
FaceChecks check_faces(const Input& in, const std::vector<char>& finite) {
  const std::size_t n = in.vertices.size(), n_faces = in.faces.size();
  FaceChecks c;
  c.usable.assign(n_faces, 1);
  c.referenced.assign(n, 0);
  std::vector<VertexId> scratch;
  for (std::size_t f = 0; f < n_faces; ++f) {
    const VertexId* idx = in.faces.begin(f);
    const std::size_t k = in.faces.arity(f);
    bool in_range = true;
    for (std::size_t i = 0; i < k; ++i) {
      if (idx[i] >= n) {
        if (in_range)
          c.out_of_range.add_lazy([&] { return face_name(in, f) + " uses vertex " + std::to_string(idx[i]); });
        in_range = false;
      } else {
        c.referenced[idx[i]] = 1;
      }
    }
    if (!in_range) {
      c.usable[f] = 0;
      continue;
    }
    if (k < 3) {
      c.degenerate.add_lazy([&] { return face_name(in, f) + " has only " + plural(k, "vertex", "vertices"); });
      c.usable[f] = 0;
      continue;
    }
    VertexId repeated = 0;
    if (repeated_vertex(idx, k, scratch, repeated)) {
      c.degenerate.add_lazy([&] { return face_name(in, f) + " repeats vertex " + std::to_string(repeated); });
      c.usable[f] = 0;
      continue;
    }
    if (k > 3) c.polygons.add_lazy([&] { return face_name(in, f) + " has " + std::to_string(k) + " vertices"; });
    bool all_finite = true;
    for (std::size_t i = 0; i < k; ++i) all_finite = all_finite && finite[idx[i]];
    if (all_finite) {
      double longest = 0;
      const double twice_area = norm(newell(in.vertices, idx, k, longest));
      if (!(twice_area > kDegenerateRatio * longest * longest)) c.zero_area.add_lazy([&] { return face_name(in, f); });
    }
  }
  return c;
}

// The remedy for zero-area faces depends on whether the loader repairs caps.
const char* zero_area_remedy(ZeroAreaHint hint) {
  return hint == ZeroAreaHint::repaired_on_load
             ? "load_mesh repairs caps (a vertex lying on the opposite edge) by an edge flip; others must be "
               "removed"
         : hint == ZeroAreaHint::repair_off
             ? "remove them, or set MeshLoadOptions::repair_zero_area to flip away caps (a vertex lying on "
               "the opposite edge)"
             : "remove them (caps, where a vertex lies on the opposite edge, are repaired by an edge flip "
               "when a mesh is loaded)";
}

void report_face_problems(const Input& in, const FaceChecks& c, MeshValidation& result) {
  const std::size_t n = in.vertices.size();
  if (c.out_of_range.count)
    report(result, "out-of-range-indices", c.out_of_range.count,
           plural(c.out_of_range.count, "face refers", "faces refer") +
               " to vertices that do not exist (first: " + c.out_of_range.firsts() + "; the mesh has " +
               plural(n, "vertex", "vertices") + ", indices 0-" + std::to_string(n - 1) +
               ", counted from 0: in an OBJ file, which counts from 1, add 1); the face "
               "list does not match the vertex list");
  if (c.degenerate.count)
    report(result, "degenerate-faces", c.degenerate.count,
           plural(c.degenerate.count, "degenerate face", "degenerate faces") + " (first: " + c.degenerate.firsts() +
               "); remove them or repair the mesh");
  if (c.zero_area.count)
    report(result, "zero-area-faces", c.zero_area.count,
           plural(c.zero_area.count, "face has", "faces have") + " zero area (first: " + c.zero_area.firsts() + "); " +
               zero_area_remedy(in.zero_area_hint));
  if (c.polygons.count && !in.triangulate)
    report(result, "non-triangle-faces", c.polygons.count,
           plural(c.polygons.count, "face is not a triangle", "faces are not triangles") +
               " (first: " + c.polygons.firsts() +
               "); refused because triangulation is off (MeshLoadOptions::triangulate = "
               "false); enable it or triangulate the file");
}

// Half-edges of the usable faces, grouped by undirected edge: a counting sort by the smaller
// vertex, then a sort of each (tiny) bucket.
std::vector<HalfEdge> sorted_half_edges(const Input& in, const std::vector<char>& usable) {
  const std::size_t n = in.vertices.size(), n_faces = in.faces.size();
  std::vector<std::size_t> bucket(n + 1, 0);
  std::size_t n_half_edges = 0;
  for (std::size_t f = 0; f < n_faces; ++f) {
    if (!usable[f]) continue;
    const std::size_t k = in.faces.arity(f);
    const VertexId* idx = in.faces.begin(f);
    for (std::size_t i = 0; i < k; ++i) ++bucket[std::min(idx[i], idx[(i + 1) % k]) + 1];
    n_half_edges += k;
  }
  for (std::size_t v = 0; v < n; ++v) bucket[v + 1] += bucket[v];
  std::vector<HalfEdge> half_edges(n_half_edges);
  {
    std::vector<std::size_t> fill(bucket.begin(), bucket.end() - 1);
    for (std::size_t f = 0; f < n_faces; ++f) {
      if (!usable[f]) continue;
      const std::size_t k = in.faces.arity(f);
      const VertexId* idx = in.faces.begin(f);
      for (std::size_t i = 0; i < k; ++i) {
        const VertexId a = idx[i], b = idx[(i + 1) % k];
        const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
        half_edges[fill[lo]++] = {lo << 32 | hi, static_cast<std::uint32_t>(f),
                                  static_cast<std::uint32_t>(in.faces.offsets[f] + i), a < b};
      }
    }
  }
  for (std::size_t v = 0; v < n; ++v)
    std::sort(half_edges.begin() + static_cast<std::ptrdiff_t>(bucket[v]),
              half_edges.begin() + static_cast<std::ptrdiff_t>(bucket[v + 1]),
              [](const HalfEdge& x, const HalfEdge& y) { return x.key != y.key ? x.key < y.key : x.face < y.face; });
  return half_edges;
}

std::string edge_name(std::uint64_t key) { return std::to_string(key >> 32) + "-" + std::to_string(key & 0xffffffffu); }

// The CSR position of the corner that follows `corner` in its face.
std::uint32_t next_corner(const FaceTable& faces, std::uint32_t face, std::uint32_t corner) {
  const std::size_t start = faces.offsets[face], k = faces.arity(face);
  return static_cast<std::uint32_t>(start + (corner - start + 1) % k);
}

// What the pass over undirected edges finds: the offending edges, the corners joined into
// fans around each vertex, and the vertices of non-manifold edges (their fans are not judged).
struct EdgeChecks {
  Tally boundary, non_manifold_edges, flipped;
  UnionFind corners;
  std::vector<char> on_non_manifold_edge;
  EdgeChecks(std::size_t n_corners, std::size_t n) : corners(n_corners), on_non_manifold_edge(n, 0) {}
};

// Join the two faces' corners at each end of their shared edge (the fan around a vertex).
void join_fans(const FaceTable& faces, std::uint64_t key, const HalfEdge& x, const HalfEdge& y, UnionFind& corners) {
  const std::uint32_t x_next = next_corner(faces, x.face, x.corner), y_next = next_corner(faces, y.face, y.corner);
  const VertexId lo = static_cast<VertexId>(key >> 32);
  const std::uint32_t x_lo = faces.indices[x.corner] == lo ? x.corner : x_next;
  const std::uint32_t x_hi = x_lo == x.corner ? x_next : x.corner;
  const std::uint32_t y_lo = faces.indices[y.corner] == lo ? y.corner : y_next;
  const std::uint32_t y_hi = y_lo == y.corner ? y_next : y.corner;
  corners.unite(x_lo, y_lo);
  corners.unite(x_hi, y_hi);
}

EdgeChecks check_edges(const Input& in, const std::vector<HalfEdge>& half_edges) {
  EdgeChecks c(in.faces.indices.size(), in.vertices.size());
  for (std::size_t i = 0; i < half_edges.size();) {
    std::size_t j = i + 1;
    while (j < half_edges.size() && half_edges[j].key == half_edges[i].key) ++j;
    const std::size_t m = j - i;
    const std::uint64_t key = half_edges[i].key;
    if (m == 1) {
      c.boundary.add_lazy([&] { return "vertices " + edge_name(key); });
    } else if (m > 2) {
      c.non_manifold_edges.add_lazy([&] {
        std::vector<std::string> fs;
        for (std::size_t r = i; r < j && fs.size() < 4; ++r) fs.push_back(std::to_string(half_edges[r].face));
        return "vertices " + edge_name(key) + " in " + std::to_string(m) + " faces: " + join(fs, m);
      });
      c.on_non_manifold_edge[key >> 32] = c.on_non_manifold_edge[key & 0xffffffffu] = 1;
    } else {
      const HalfEdge& x = half_edges[i];
      const HalfEdge& y = half_edges[j - 1];
      if (x.forward == y.forward)
        c.flipped.add_lazy([&] {
          return "vertices " + edge_name(key) + " in faces " + std::to_string(x.face) + " and " +
                 std::to_string(y.face);
        });
      join_fans(in.faces, key, x, y, c.corners);
    }
    i = j;
  }
  return c;
}

void report_edge_problems(const EdgeChecks& c, MeshValidation& result) {
  if (c.boundary.count)
    report(result, "boundary-edges", c.boundary.count,
           "not a closed 2-manifold: " + plural(c.boundary.count, "boundary edge", "boundary edges") +
               " (first: " + c.boundary.firsts() + "); fill the holes so that every edge has exactly two faces");
  if (c.non_manifold_edges.count)
    report(result, "non-manifold-edges", c.non_manifold_edges.count,
           "not a 2-manifold: " + plural(c.non_manifold_edges.count, "edge is", "edges are") +
               " shared by more than two faces (first: " + c.non_manifold_edges.firsts() +
               "); remove the extra faces or split the edges");
}

// A vertex is manifold when its corners form one fan (one connected set through shared edges).
void check_vertex_fans(const Input& in, const std::vector<char>& usable, EdgeChecks& edges, MeshValidation& result) {
  const std::size_t n = in.vertices.size(), n_faces = in.faces.size();
  std::vector<std::size_t> start(n + 1, 0);
  for (std::size_t f = 0; f < n_faces; ++f)
    if (usable[f])
      for (std::size_t c = in.faces.offsets[f]; c < in.faces.offsets[f + 1]; ++c) ++start[in.faces.indices[c] + 1];
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<std::size_t> roots(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t f = 0; f < n_faces; ++f)
    if (usable[f])
      for (std::size_t c = in.faces.offsets[f]; c < in.faces.offsets[f + 1]; ++c)
        roots[fill[in.faces.indices[c]]++] = edges.corners.find(c);
  Tally pinched;
  for (std::size_t v = 0; v < n; ++v) {
    auto first = roots.begin() + static_cast<std::ptrdiff_t>(start[v]);
    auto last = roots.begin() + static_cast<std::ptrdiff_t>(start[v + 1]);
    if (last - first < 2 || edges.on_non_manifold_edge[v]) continue;
    std::sort(first, last);
    const auto fans = static_cast<std::size_t>(std::unique(first, last) - first);
    if (fans > 1)
      pinched.add_lazy([&] { return vertex_name(in, v) + " with " + std::to_string(fans) + " separate fans"; });
  }
  if (pinched.count)
    report(result, "non-manifold-vertices", pinched.count,
           "not a 2-manifold: " + plural(pinched.count, "vertex joins", "vertices join") +
               " separate sheets of faces (first: " + pinched.firsts() +
               "); the surface touches itself there: duplicate the vertex per sheet or remove a sheet");
}

void report_orientation(const EdgeChecks& c, MeshValidation& result) {
  if (c.flipped.count)
    report(result, "inconsistent-orientation", c.flipped.count,
           "inconsistent orientation: " + plural(c.flipped.count, "edge is", "edges are") +
               " traversed in the same direction by both of its faces (first: " + c.flipped.firsts() +
               "); reorient the faces consistently");
}

// Connected components (through shared vertices) of the usable faces.
void check_components(const Input& in, const std::vector<char>& usable, MeshValidation& result) {
  const std::size_t n = in.vertices.size(), n_faces = in.faces.size();
  UnionFind parts(n);
  for (std::size_t f = 0; f < n_faces; ++f) {
    if (!usable[f]) continue;
    const VertexId* idx = in.faces.begin(f);
    for (std::size_t i = 1; i < in.faces.arity(f); ++i) parts.unite(idx[0], idx[i]);
  }
  std::vector<std::size_t> faces_in(n, 0);
  for (std::size_t f = 0; f < n_faces; ++f)
    if (usable[f]) ++faces_in[parts.find(in.faces.begin(f)[0])];
  std::vector<std::size_t> sizes;
  for (std::size_t v = 0; v < n; ++v)
    if (faces_in[v]) sizes.push_back(faces_in[v]);
  if (sizes.size() <= 1) return;
  std::sort(sizes.rbegin(), sizes.rend());
  std::vector<std::string> shown;
  for (std::size_t i = 0; i < std::min(sizes.size(), kShown); ++i) shown.push_back(std::to_string(sizes[i]));
  report(result, "components", sizes.size(),
         std::to_string(sizes.size()) + " connected components (faces per component: " + join(shown, sizes.size()) +
             "); a single connected surface is required: keep the largest component or load the parts as "
             "separate meshes");
}

void check_unreferenced(const Input& in, const std::vector<char>& referenced, MeshValidation& result) {
  Tally unused;
  for (std::size_t v = 0; v < in.vertices.size(); ++v)
    if (!referenced[v]) unused.add_lazy([&] { return vertex_name(in, v); });
  if (unused.count)
    report(result, "unreferenced-vertices", unused.count,
           plural(unused.count, "vertex is", "vertices are") + " not used by any face (first: " + unused.firsts() +
               "); remove the unused vertices");
}

MeshValidation run(const Input& in) {
  MeshValidation result;
  const std::size_t n = in.vertices.size();
  const std::size_t n_faces = in.faces.size();
  if (n == 0 || n_faces == 0) {
    report(result, "empty", 1,
           "the mesh is empty (" + plural(n, "vertex", "vertices") + ", " + plural(n_faces, "face", "faces") +
               "); the file holds no surface");
    return result;
  }
  const std::vector<char> finite = check_coordinates(in, result);
  const FaceChecks faces = check_faces(in, finite);
  report_face_problems(in, faces, result);
  EdgeChecks edges = check_edges(in, sorted_half_edges(in, faces.usable));
  report_edge_problems(edges, result);
  check_vertex_fans(in, faces.usable, edges, result);
  report_orientation(edges, result);
  check_components(in, faces.usable, result);
  check_unreferenced(in, faces.referenced, result);
  return result;
}

}  // namespace

bool MeshValidation::has(const std::string& kind) const {
  return std::any_of(problems.begin(), problems.end(), [&](const MeshProblem& p) { return p.kind == kind; });
}

std::string MeshValidation::message(const std::string& source) const {
  const std::string name = source.empty() ? std::string("mesh") : source;
  if (problems.empty()) return name + ": valid closed 2-manifold";
  if (problems.size() == 1) return name + ": " + problems.front().detail;
  std::string s = name + ": " + std::to_string(problems.size()) + " problems:";
  for (std::size_t i = 0; i < problems.size(); ++i) s += "\n  " + std::to_string(i + 1) + ". " + problems[i].detail;
  return s;
}

MeshValidation validate_mesh(const PolygonSoup& soup, const MeshLoadOptions& options) {
  std::vector<Vec3> scaled;
  Input in{detail::at_unit_scale(soup.vertices, scaled),
           {},
           &soup.vertex_lines,
           &soup.face_lines,
           options.triangulate,
           options.repair_zero_area ? ZeroAreaHint::repaired_on_load : ZeroAreaHint::repair_off};
  in.faces.offsets.reserve(soup.faces.size() + 1);
  in.faces.offsets.push_back(0);
  for (const auto& f : soup.faces) {
    in.faces.indices.insert(in.faces.indices.end(), f.begin(), f.end());
    in.faces.offsets.push_back(in.faces.indices.size());
  }
  return run(in);
}

MeshValidation validate_mesh(const TriangleMesh& mesh) {
  std::vector<Vec3> scaled;
  Input in{detail::at_unit_scale(mesh.vertices, scaled), {}, nullptr, nullptr, true, ZeroAreaHint::mesh};
  in.faces.offsets.resize(mesh.triangles.size() + 1);
  for (std::size_t f = 0; f <= mesh.triangles.size(); ++f) in.faces.offsets[f] = 3 * f;
  in.faces.indices.reserve(3 * mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) in.faces.indices.insert(in.faces.indices.end(), t.begin(), t.end());
  return run(in);
}

}  // namespace sfx
