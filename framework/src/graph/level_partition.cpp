// The level-set partition behind G^f. Every vertex with f(v) equal to a level counts as lying above
// it (I(v) = number of levels <= f(v)), so each level is a regular value of the perturbed function
// and all combinatorics below are exact; only positions and measures use the real values.
//
// A face t is split into one piece per interval k in [min I, max I] of its corners; pieces of two
// faces sharing an edge are the same region in every interval the edge meets. A level j crosses an
// edge whose corners lie on both sides of it; in a crossed face the crossing points on its two
// crossed edges are joined by a contour segment. Everything is linear in faces + crossings.
#include "graph/level_partition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>

#include <sfx/error.hpp>

namespace sfx::detail {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

std::string mesh_label(const TriangleMesh& mesh) {
  return mesh.source.empty() ? std::string("mesh") : "mesh '" + mesh.source + "'";
}

// Union-find whose root is always the smallest index of its set (deterministic node numbering).
class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a < b)
      parent_[b] = a;
    else if (b < a)
      parent_[a] = b;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

struct PolyPoint {
  Vec3 p;
  double f;
};

// Sutherland-Hodgman clip of a convex polygon to f >= c (above) or f <= c (below).
int clip(const PolyPoint* in, int n, PolyPoint* out, double c, bool above) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const PolyPoint& a = in[i];
    const PolyPoint& b = in[(i + 1) % n];
    const bool keep_a = above ? a.f >= c : a.f <= c;
    const bool keep_b = above ? b.f >= c : b.f <= c;
    if (keep_a) out[m++] = a;
    if (keep_a != keep_b) {  // then a.f != b.f
      const double s = (c - a.f) / (b.f - a.f);
      out[m++] = {a.p * (1 - s) + b.p * s, c};
    }
  }
  return m;
}

struct NodeAccumulator {
  double area = 0;
  Vec3 moment;  // sum of area * centroid
  double f_integral = 0;
  long long v = 0, e = 0, faces = 0;
  double f_min = std::numeric_limits<double>::infinity();
  double f_max = -std::numeric_limits<double>::infinity();

  void add_polygon(const PolyPoint* poly, int n) {
    for (int i = 1; i + 1 < n; ++i) {
      const double a = triangle_area(poly[0].p, poly[i].p, poly[i + 1].p);
      area += a;
      moment += (poly[0].p + poly[i].p + poly[i + 1].p) * (a / 3.0);
      f_integral += a * (poly[0].f + poly[i].f + poly[i + 1].f) / 3.0;
    }
  }
  void add_value(double x) {
    f_min = std::min(f_min, x);
    f_max = std::max(f_max, x);
  }
};

struct ArcDraft {
  std::uint32_t level;
  std::uint32_t first;  // smallest crossing id on the contour
  BoundaryComponent arc;
  std::vector<char> at_vertex;  // per polyline point: it is the (upper) mesh vertex itself
};

std::uint32_t checked_count(std::size_t n, const char* what, const TriangleMesh& mesh) {
  if (n >= kNone) {
    std::ostringstream msg;
    msg << "skeletal graph of " << mesh_label(mesh) << ": " << n << " " << what
        << " exceed the 32-bit index range; use fewer levels";
    throw Error(msg.str());
  }
  return std::uint32_t(n);
}

// Every face must use three distinct existing vertices before its edges are paired.
void check_triangles(const TriangleMesh& mesh) {
  const std::size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    for (auto v : tri) {
      if (v >= nv) {
        std::ostringstream msg;
        msg << mesh_label(mesh) << ": face " << t << " references vertex " << v << " but the mesh has " << nv
            << " vertices";
        throw MeshError(msg.str());
      }
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      std::ostringstream msg;
      msg << mesh_label(mesh) << ": face " << t << " (" << tri[0] << ", " << tri[1] << ", " << tri[2]
          << ") repeats a vertex; remove degenerate faces before building the skeletal graph";
      throw MeshError(msg.str());
    }
  }
}

// Half-edge ids (3 t + i) bucketed by their smaller endpoint (counting sort): the half-edges
// from vertex a are half[start[a]] .. half[start[a + 1] - 1].
struct HalfEdgeBuckets {
  std::vector<std::uint32_t> start, half;
};

HalfEdgeBuckets half_edges_by_low_end(const TriangleMesh& mesh) {
  const std::size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  HalfEdgeBuckets buckets;
  auto& start = buckets.start;
  start.assign(nv + 1, 0);
  for (const auto& tri : mesh.triangles)
    for (int i = 0; i < 3; ++i) ++start[std::min(tri[i], tri[(i + 1) % 3]) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  auto& half = buckets.half;
  half.resize(nt * 3);
  for (std::size_t t = 0; t < nt; ++t)
    for (int i = 0; i < 3; ++i) {
      const auto& tri = mesh.triangles[t];
      half[fill[std::min(tri[i], tri[(i + 1) % 3])]++] = std::uint32_t(3 * t + i);
    }
  return buckets;
}

// The larger endpoint of half-edge h.
VertexId other_end(const TriangleMesh& mesh, std::uint32_t h) {
  const auto& tri = mesh.triangles[h / 3];
  return std::max(tri[h % 3], tri[(h % 3 + 1) % 3]);
}

using HalfEdgeIt = std::vector<std::uint32_t>::const_iterator;

// Kept out of the pairing loop: messages are built only on failure.
[[noreturn]] void throw_not_two_faces(const TriangleMesh& mesh, std::size_t a, VertexId b, HalfEdgeIt first,
                                      HalfEdgeIt last) {
  std::ostringstream msg;
  msg << mesh_label(mesh) << ": edge (" << a << ", " << b << ") lies in " << (last - first) << " face(s) (";
  for (auto f = first; f != last; ++f) msg << (f == first ? "" : ", ") << *f / 3;
  msg << "); the skeletal graph needs a closed 2-manifold where every edge is shared by "
         "exactly two faces";
  throw MeshError(msg.str());
}

[[noreturn]] void throw_inconsistent(const TriangleMesh& mesh, std::uint32_t h0, std::uint32_t h1, std::size_t a,
                                     VertexId b) {
  std::ostringstream msg;
  msg << mesh_label(mesh) << ": faces " << h0 / 3 << " and " << h1 / 3 << " are inconsistently oriented along edge ("
      << a << ", " << b << "); orient all faces counter-clockwise seen from outside";
  throw MeshError(msg.str());
}

}  // namespace

MeshEdges build_mesh_edges(const TriangleMesh& mesh) {
  const std::size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  if (nt == 0) throw MeshError("skeletal graph of " + mesh_label(mesh) + ": the mesh has no faces");
  checked_count(nt * 3, "half-edges", mesh);
  check_triangles(mesh);
  HalfEdgeBuckets buckets = half_edges_by_low_end(mesh);
  const auto& start = buckets.start;
  auto& half = buckets.half;

  // Within a bucket, the half-edges of one edge end up adjacent; each edge must have exactly two,
  // running opposite ways.
  MeshEdges edges;
  edges.face_edges.resize(nt);
  edges.ends.reserve(nt * 3 / 2);
  edges.faces.reserve(nt * 3 / 2);
  for (std::size_t a = 0; a < nv; ++a) {
    auto first = half.begin() + start[a], last = half.begin() + start[a + 1];
    std::sort(first, last, [&](std::uint32_t x, std::uint32_t y) {
      const auto bx = other_end(mesh, x), by = other_end(mesh, y);
      return bx != by ? bx < by : x < y;
    });
    for (auto it = first; it != last;) {
      auto group_end = it;
      while (group_end != last && other_end(mesh, *group_end) == other_end(mesh, *it)) ++group_end;
      const auto b = other_end(mesh, *it);
      if (group_end - it != 2) throw_not_two_faces(mesh, a, b, it, group_end);
      const std::uint32_t h0 = it[0], h1 = it[1];
      if (mesh.triangles[h0 / 3][h0 % 3] == mesh.triangles[h1 / 3][h1 % 3]) throw_inconsistent(mesh, h0, h1, a, b);
      const auto id = std::uint32_t(edges.ends.size());
      edges.ends.push_back({VertexId(a), b});
      edges.faces.push_back({FaceId(h0 / 3), FaceId(h1 / 3)});
      edges.face_edges[h0 / 3][h0 % 3] = id;
      edges.face_edges[h1 / 3][h1 % 3] = id;
      it = group_end;
    }
  }
  return edges;
}

namespace {

// What every stage of the partition reads.
struct LevelInput {
  const TriangleMesh& mesh;
  const MeshEdges& edges;
  const std::vector<double>& f;
  const std::vector<double>& levels;
};

// Pieces (t, k), k in [first[t], last[t]], numbered face by face; piece_node is filled once the
// regions are known.
struct Pieces {
  std::vector<std::uint32_t> interval;  // per vertex: I(v)
  std::vector<std::uint32_t> first, last, offset;
  std::size_t count = 0;
  std::vector<NodeId> piece_node;

  std::uint32_t piece(std::size_t t, std::uint32_t k) const { return offset[t] + (k - first[t]); }
  NodeId node(std::size_t t, std::uint32_t k) const { return piece_node[piece(t, k)]; }
  // The intervals edge e meets: [min I, max I] of its ends.
  std::pair<std::uint32_t, std::uint32_t> edge_range(const MeshEdges& edges, std::size_t e) const {
    const auto ia = interval[edges.ends[e][0]], ib = interval[edges.ends[e][1]];
    return std::pair<std::uint32_t, std::uint32_t>(std::min(ia, ib), std::max(ia, ib));
  }
};

Pieces number_pieces(const LevelInput& in) {
  const std::size_t nv = in.mesh.vertices.size(), nt = in.mesh.triangles.size();
  Pieces p;
  p.interval.resize(nv);
  for (std::size_t v = 0; v < nv; ++v)
    p.interval[v] = std::uint32_t(std::upper_bound(in.levels.begin(), in.levels.end(), in.f[v]) - in.levels.begin());
  p.first.resize(nt);
  p.last.resize(nt);
  p.offset.resize(nt + 1);
  std::size_t pieces = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = in.mesh.triangles[t];
    const auto i0 = p.interval[tri[0]], i1 = p.interval[tri[1]], i2 = p.interval[tri[2]];
    p.first[t] = std::min({i0, i1, i2});
    p.last[t] = std::max({i0, i1, i2});
    p.offset[t] = std::uint32_t(pieces);
    pieces += p.last[t] - p.first[t] + 1;
    if (pieces >= kNone) checked_count(pieces, "face pieces", in.mesh);
  }
  p.offset[nt] = std::uint32_t(pieces);
  p.count = pieces;
  return p;
}

// Regions: pieces glued across edges, interval by interval. Nodes are numbered by (interval,
// root piece); fills p.piece_node and returns each node's (interval, root piece).
std::vector<std::pair<std::uint32_t, std::uint32_t>> number_regions(const LevelInput& in, Pieces& p) {
  const std::size_t nt = in.mesh.triangles.size(), ne = in.edges.ends.size();
  UnionFind regions(p.count);
  for (std::size_t e = 0; e < ne; ++e) {
    const auto [lo, hi] = p.edge_range(in.edges, e);
    const auto t0 = in.edges.faces[e][0], t1 = in.edges.faces[e][1];
    for (std::uint32_t k = lo; k <= hi; ++k) regions.unite(p.piece(t0, k), p.piece(t1, k));
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> roots;
  for (std::size_t t = 0; t < nt; ++t)
    for (std::uint32_t k = p.first[t]; k <= p.last[t]; ++k) {
      const auto piece = p.piece(t, k);
      if (regions.find(piece) == piece) roots.push_back({k, piece});
    }
  std::sort(roots.begin(), roots.end());
  p.piece_node.assign(p.count, kNone);
  for (std::size_t n = 0; n < roots.size(); ++n) p.piece_node[roots[n].second] = NodeId(n);
  for (std::uint32_t piece = 0; piece < p.count; ++piece) p.piece_node[piece] = p.piece_node[regions.find(piece)];
  return roots;
}

// Faces of each region's cell complex: the clipped pieces (area, centroid, integral of f).
void add_face_pieces(const LevelInput& in, const Pieces& p, std::vector<NodeAccumulator>& acc) {
  const auto& P = in.mesh.vertices;
  const auto& f = in.f;
  for (std::size_t t = 0; t < in.mesh.triangles.size(); ++t) {
    const auto& tri = in.mesh.triangles[t];
    const PolyPoint corners[3] = {{P[tri[0]], f[tri[0]]}, {P[tri[1]], f[tri[1]]}, {P[tri[2]], f[tri[2]]}};
    for (std::uint32_t k = p.first[t]; k <= p.last[t]; ++k) {
      auto& a = acc[p.node(t, k)];
      ++a.faces;
      if (p.first[t] == p.last[t]) {
        a.add_polygon(corners, 3);
        continue;
      }
      PolyPoint buf0[8], buf1[8];
      int n = 3;
      std::copy(corners, corners + 3, buf0);
      const PolyPoint* poly = buf0;
      if (k > p.first[t]) {
        n = clip(poly, n, buf1, in.levels[k - 1], true);
        poly = buf1;
      }
      if (k < p.last[t]) {
        PolyPoint* out = poly == buf0 ? buf1 : buf0;
        n = clip(poly, n, out, in.levels[k], false);
        poly = out;
      }
      a.add_polygon(poly, n);
    }
  }
}

// Original vertices: each belongs to the region of its interval in the first face that uses it.
void add_mesh_vertices(const LevelInput& in, const Pieces& p, std::vector<NodeAccumulator>& acc, SkeletalGraph& graph) {
  const std::size_t nv = in.mesh.vertices.size();
  std::vector<NodeId> vertex_node(nv, kNone);
  for (std::size_t t = 0; t < in.mesh.triangles.size(); ++t)
    for (auto v : in.mesh.triangles[t])
      if (vertex_node[v] == kNone) vertex_node[v] = p.node(t, p.interval[v]);
  for (std::size_t v = 0; v < nv; ++v) {
    if (vertex_node[v] == kNone) continue;  // unreferenced vertex
    auto& a = acc[vertex_node[v]];
    ++a.v;
    a.add_value(in.f[v]);
    graph.nodes[vertex_node[v]].mesh_vertices.push_back(VertexId(v));
  }
}

// Level crossings, numbered edge by edge: edge e holds those of the levels it crosses, lowest first.
struct Crossings {
  std::vector<std::uint32_t> offset;  // per edge: [offset[e], offset[e + 1])
  std::vector<std::uint32_t> edge;    // per crossing
  std::uint32_t count = 0;

  std::uint32_t id(const Pieces& p, const MeshEdges& edges, std::uint32_t e, std::uint32_t j) const {
    return offset[e] + (j - p.edge_range(edges, e).first);
  }
  std::uint32_t level(const Pieces& p, const MeshEdges& edges, std::uint32_t c) const {
    return p.edge_range(edges, edge[c]).first + (c - offset[edge[c]]);
  }
};

// Edge pieces and crossing points (a crossing is a vertex of the regions on both sides).
Crossings add_edge_pieces(const LevelInput& in, const Pieces& p, std::vector<NodeAccumulator>& acc) {
  const std::size_t ne = in.edges.ends.size();
  Crossings x;
  x.offset.resize(ne + 1);
  std::size_t crossings = 0;
  for (std::size_t e = 0; e < ne; ++e) {
    const auto [lo, hi] = p.edge_range(in.edges, e);
    const auto t0 = in.edges.faces[e][0];
    x.offset[e] = std::uint32_t(crossings);
    crossings += hi - lo;
    if (crossings >= kNone) checked_count(crossings, "level crossings", in.mesh);
    for (std::uint32_t k = lo; k <= hi; ++k) ++acc[p.node(t0, k)].e;
    for (std::uint32_t j = lo; j < hi; ++j) {
      ++acc[p.node(t0, j)].v;
      ++acc[p.node(t0, j + 1)].v;
    }
  }
  x.offset[ne] = std::uint32_t(crossings);
  x.count = std::uint32_t(crossings);
  x.edge.resize(crossings);
  for (std::size_t e = 0; e < ne; ++e)
    for (auto c = x.offset[e]; c < x.offset[e + 1]; ++c) x.edge[c] = std::uint32_t(e);
  return x;
}

// Contour segments. In a face (CCW from outside) crossed by level j, exactly one directed edge
// goes up through j and one goes down; the segment runs from the down crossing to the up
// crossing, which keeps the upper region on its left seen from outside. Each crossing starts
// exactly one segment, so the contours are the cycles of the returned `next`.
std::vector<std::uint32_t> link_contours(const LevelInput& in, const Pieces& p, const Crossings& x,
                                         std::vector<NodeAccumulator>& acc) {
  std::vector<std::uint32_t> next(x.count, kNone);
  for (std::size_t t = 0; t < in.mesh.triangles.size(); ++t) {
    const auto& tri = in.mesh.triangles[t];
    for (std::uint32_t j = p.first[t]; j < p.last[t]; ++j) {
      int up = -1, down = -1;
      for (int i = 0; i < 3; ++i) {
        const auto ia = p.interval[tri[i]], ib = p.interval[tri[(i + 1) % 3]];
        if (ia <= j && j < ib)
          up = i;
        else if (ib <= j && j < ia)
          down = i;
      }
      const auto from = x.id(p, in.edges, in.edges.face_edges[t][down], j);
      const auto to = x.id(p, in.edges, in.edges.face_edges[t][up], j);
      if (next[from] != kNone) {
        std::ostringstream msg;
        msg << mesh_label(in.mesh) << ": inconsistent face orientation near face " << t;
        throw MeshError(msg.str());
      }
      next[from] = to;
      ++acc[p.node(t, j)].e;
      ++acc[p.node(t, j + 1)].e;
    }
  }
  return next;
}

// Where crossing c lies on its edge; at the upper end itself when f equals the level there.
Vec3 crossing_point(const LevelInput& in, const Pieces& p, const Crossings& x, std::uint32_t c, char& at_vertex) {
  const auto e = x.edge[c];
  const auto j = x.level(p, in.edges, c);
  VertexId a = in.edges.ends[e][0], b = in.edges.ends[e][1];
  if (p.interval[a] > p.interval[b]) std::swap(a, b);
  const double level = in.levels[j];
  at_vertex = in.f[b] == level;
  const auto& P = in.mesh.vertices;
  if (at_vertex) return P[b];
  const double s = (level - in.f[a]) / (in.f[b] - in.f[a]);
  return P[a] * (1 - s) + P[b] * s;
}

// Drops the points that repeat the first one at the end of a closed polyline, then measures it.
void close_and_measure(ArcDraft& d) {
  while (d.arc.polyline.size() > 1 && d.arc.polyline.back() == d.arc.polyline.front()) {
    d.arc.polyline.pop_back();
    d.at_vertex.pop_back();
  }
  const auto& line = d.arc.polyline;
  Vec3 weighted;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const Vec3& p = line[i];
    const Vec3& q = line[(i + 1) % line.size()];
    const double len = distance(p, q);
    d.arc.length += len;
    weighted += (p + q) * (0.5 * len);
  }
  d.arc.barycenter = d.arc.length > 0 ? weighted / d.arc.length : line.front();
}

// The contour through crossing c0 (the cycle of `next`), as an arc between the regions below
// and above its level; marks its crossings visited.
ArcDraft trace_contour(const LevelInput& in, const Pieces& p, const Crossings& x,
                       const std::vector<std::uint32_t>& next, std::uint32_t c0, std::vector<char>& visited) {
  const auto e0 = x.edge[c0];
  const auto j = x.level(p, in.edges, c0);
  ArcDraft d;
  d.level = j;
  d.first = c0;
  d.arc.level = j;
  d.arc.lower = p.node(in.edges.faces[e0][0], j);
  d.arc.upper = p.node(in.edges.faces[e0][0], j + 1);
  std::uint32_t c = c0;
  do {
    if (next[c] == kNone) {
      std::ostringstream msg;
      msg << mesh_label(in.mesh) << ": a contour of level " << in.levels[j] << " ends at edge ("
          << in.edges.ends[x.edge[c]][0] << ", " << in.edges.ends[x.edge[c]][1]
          << "); the mesh is not a closed oriented 2-manifold";
      throw MeshError(msg.str());
    }
    visited[c] = 1;
    char at_vertex = 0;
    const Vec3 point = crossing_point(in, p, x, c, at_vertex);
    // A contour through a mesh vertex meets it from several edges: keep one point.
    if (d.arc.polyline.empty() || point != d.arc.polyline.back()) {
      d.arc.polyline.push_back(point);
      d.at_vertex.push_back(at_vertex);
    }
    c = next[c];
  } while (c != c0);
  close_and_measure(d);
  return d;
}

// All contours, ordered by (level, first crossing).
std::vector<ArcDraft> trace_contours(const LevelInput& in, const Pieces& p, const Crossings& x,
                                     const std::vector<std::uint32_t>& next) {
  std::vector<ArcDraft> drafts;
  std::vector<char> visited(x.count, 0);
  for (std::uint32_t c0 = 0; c0 < x.count; ++c0)
    if (!visited[c0]) drafts.push_back(trace_contour(in, p, x, next, c0, visited));
  std::sort(drafts.begin(), drafts.end(), [](const ArcDraft& a, const ArcDraft& b) {
    return a.level != b.level ? a.level < b.level : a.first < b.first;
  });
  return drafts;
}

// Each arc bounds the regions below and above it, and its level is a value of f on both.
void attach_arcs(const std::vector<ArcDraft>& drafts, const std::vector<double>& levels,
                 std::vector<NodeAccumulator>& acc, SkeletalGraph& graph) {
  graph.arcs.reserve(drafts.size());
  for (std::size_t i = 0; i < drafts.size(); ++i) {
    const auto& arc = drafts[i].arc;
    graph.nodes[arc.lower].boundary.push_back(ArcId(i));
    graph.nodes[arc.upper].boundary.push_back(ArcId(i));
    acc[arc.lower].add_value(levels[arc.level]);
    acc[arc.upper].add_value(levels[arc.level]);
  }
}

// A region's points (its mesh vertices, then its contours' points; a contour point at a mesh
// vertex goes only to the region below, as the region above already lists that vertex), its
// measures and its topology.
void finish_region(NodeId n, const NodeAccumulator& a, const std::vector<ArcDraft>& drafts, const std::vector<Vec3>& P,
                   Region& region) {
  region.vertices.reserve(region.mesh_vertices.size());
  for (auto v : region.mesh_vertices) region.vertices.push_back(P[v]);
  for (auto id : region.boundary) {
    const auto& d = drafts[id];
    const bool upper = d.arc.upper == n;
    for (std::size_t i = 0; i < d.arc.polyline.size(); ++i)
      if (!(upper && d.at_vertex[i])) region.vertices.push_back(d.arc.polyline[i]);
  }
  region.area = a.area;
  region.f_min = a.f_min;
  region.f_max = a.f_max;
  if (a.area > 0) {
    region.barycenter = a.moment / a.area;
    region.f_mean = a.f_integral / a.area;
  } else {  // a region of zero measure (a contour through an extremum vertex)
    Vec3 sum;
    for (const auto& q : region.vertices) sum += q;
    region.barycenter = region.vertices.empty() ? Vec3{} : sum / double(region.vertices.size());
    region.f_mean = 0.5 * (a.f_min + a.f_max);
  }
  const long long chi = a.v - a.e + a.faces;
  region.euler_characteristic = int(chi);
  region.genus = int((2 - chi - static_cast<long long>(region.boundary.size())) / 2);
}

}  // namespace

SkeletalGraph partition_by_levels(const TriangleMesh& mesh, const MeshEdges& edges, const std::vector<double>& f,
                                  double f_min, double f_max, const std::vector<double>& levels, PieceIndex* index) {
  const LevelInput in{mesh, edges, f, levels};
  Pieces p = number_pieces(in);
  const auto roots = number_regions(in, p);

  SkeletalGraph graph;
  graph.f_min = f_min;
  graph.f_max = f_max;
  graph.levels = levels;
  graph.nodes.resize(roots.size());
  for (std::size_t n = 0; n < roots.size(); ++n) graph.nodes[n].interval = roots[n].first;
  std::vector<NodeAccumulator> acc(roots.size());

  add_face_pieces(in, p, acc);
  add_mesh_vertices(in, p, acc, graph);
  const Crossings crossings = add_edge_pieces(in, p, acc);
  const std::vector<std::uint32_t> next = link_contours(in, p, crossings, acc);
  std::vector<ArcDraft> drafts = trace_contours(in, p, crossings, next);
  attach_arcs(drafts, levels, acc, graph);
  for (std::size_t n = 0; n < graph.nodes.size(); ++n)
    finish_region(NodeId(n), acc[n], drafts, mesh.vertices, graph.nodes[n]);
  for (auto& d : drafts) graph.arcs.push_back(std::move(d.arc));

  if (index) {
    index->vertex_interval = std::move(p.interval);
    index->face_first = std::move(p.first);
    index->piece_offset = std::move(p.offset);
    index->piece_node = std::move(p.piece_node);
  }
  return graph;
}

}  // namespace sfx::detail
