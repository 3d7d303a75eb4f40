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
    if (a < b) parent_[b] = a;
    else if (b < a) parent_[a] = b;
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
  Vec3 moment;          // sum of area * centroid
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

}  // namespace

MeshEdges build_mesh_edges(const TriangleMesh& mesh) {
  const std::size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  if (nt == 0) throw MeshError("skeletal graph of " + mesh_label(mesh) + ": the mesh has no faces");
  checked_count(nt * 3, "half-edges", mesh);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    for (auto v : tri) {
      if (v >= nv) {
        std::ostringstream msg;
        msg << mesh_label(mesh) << ": face " << t << " references vertex " << v << " but the mesh has "
            << nv << " vertices";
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
  // Bucket half-edges by their smaller endpoint (counting sort), then sort each small bucket.
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const auto& tri : mesh.triangles)
    for (int i = 0; i < 3; ++i) ++start[std::min(tri[i], tri[(i + 1) % 3]) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  std::vector<std::uint32_t> half(nt * 3);  // half-edge id = 3 t + i
  for (std::size_t t = 0; t < nt; ++t)
    for (int i = 0; i < 3; ++i) {
      const auto& tri = mesh.triangles[t];
      half[fill[std::min(tri[i], tri[(i + 1) % 3])]++] = std::uint32_t(3 * t + i);
    }
  auto other_end = [&](std::uint32_t h) {
    const auto& tri = mesh.triangles[h / 3];
    return std::max(tri[h % 3], tri[(h % 3 + 1) % 3]);
  };

  MeshEdges edges;
  edges.face_edges.resize(nt);
  edges.ends.reserve(nt * 3 / 2);
  edges.faces.reserve(nt * 3 / 2);
  for (std::size_t a = 0; a < nv; ++a) {
    auto first = half.begin() + start[a], last = half.begin() + start[a + 1];
    std::sort(first, last, [&](std::uint32_t x, std::uint32_t y) {
      const auto bx = other_end(x), by = other_end(y);
      return bx != by ? bx < by : x < y;
    });
    for (auto it = first; it != last;) {
      auto group_end = it;
      while (group_end != last && other_end(*group_end) == other_end(*it)) ++group_end;
      const auto b = other_end(*it);
      const auto count = group_end - it;
      if (count != 2) {
        std::ostringstream msg;
        msg << mesh_label(mesh) << ": edge (" << a << ", " << b << ") lies in " << count << " face(s) (";
        for (auto f = it; f != group_end; ++f) msg << (f == it ? "" : ", ") << *f / 3;
        msg << "); the skeletal graph needs a closed 2-manifold where every edge is shared by "
               "exactly two faces";
        throw MeshError(msg.str());
      }
      const std::uint32_t h0 = it[0], h1 = it[1];
      const auto& t0 = mesh.triangles[h0 / 3];
      const auto& t1 = mesh.triangles[h1 / 3];
      if (t0[h0 % 3] == t1[h1 % 3]) {
        std::ostringstream msg;
        msg << mesh_label(mesh) << ": faces " << h0 / 3 << " and " << h1 / 3
            << " are inconsistently oriented along edge (" << a << ", " << b
            << "); orient all faces counter-clockwise seen from outside";
        throw MeshError(msg.str());
      }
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

SkeletalGraph partition_by_levels(const TriangleMesh& mesh, const MeshEdges& edges,
                                  const std::vector<double>& f, double f_min, double f_max,
                                  const std::vector<double>& levels, PieceIndex* index) {
  const std::size_t nv = mesh.vertices.size(), nt = mesh.triangles.size(), ne = edges.ends.size();
  const auto& P = mesh.vertices;

  std::vector<std::uint32_t> interval(nv);
  for (std::size_t v = 0; v < nv; ++v)
    interval[v] = std::uint32_t(std::upper_bound(levels.begin(), levels.end(), f[v]) - levels.begin());

  // Pieces (t, k), k in [first[t], last[t]].
  std::vector<std::uint32_t> first(nt), last(nt), offset(nt + 1);
  std::size_t pieces = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const auto i0 = interval[tri[0]], i1 = interval[tri[1]], i2 = interval[tri[2]];
    first[t] = std::min({i0, i1, i2});
    last[t] = std::max({i0, i1, i2});
    offset[t] = std::uint32_t(pieces);
    pieces += last[t] - first[t] + 1;
    if (pieces >= kNone) checked_count(pieces, "face pieces", mesh);
  }
  offset[nt] = std::uint32_t(pieces);
  auto piece = [&](std::size_t t, std::uint32_t k) { return offset[t] + (k - first[t]); };
  auto edge_range = [&](std::size_t e) {
    const auto ia = interval[edges.ends[e][0]], ib = interval[edges.ends[e][1]];
    return std::pair<std::uint32_t, std::uint32_t>(std::min(ia, ib), std::max(ia, ib));
  };

  // Regions: pieces glued across edges, interval by interval.
  UnionFind regions(pieces);
  for (std::size_t e = 0; e < ne; ++e) {
    const auto [lo, hi] = edge_range(e);
    const auto t0 = edges.faces[e][0], t1 = edges.faces[e][1];
    for (std::uint32_t k = lo; k <= hi; ++k) regions.unite(piece(t0, k), piece(t1, k));
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> roots;  // (interval, piece)
  for (std::size_t t = 0; t < nt; ++t)
    for (std::uint32_t k = first[t]; k <= last[t]; ++k) {
      const auto p = piece(t, k);
      if (regions.find(p) == p) roots.push_back({k, p});
    }
  std::sort(roots.begin(), roots.end());
  std::vector<NodeId> piece_node(pieces, kNone);
  for (std::size_t n = 0; n < roots.size(); ++n) piece_node[roots[n].second] = NodeId(n);
  for (std::uint32_t p = 0; p < pieces; ++p) piece_node[p] = piece_node[regions.find(p)];

  SkeletalGraph graph;
  graph.f_min = f_min;
  graph.f_max = f_max;
  graph.levels = levels;
  graph.nodes.resize(roots.size());
  for (std::size_t n = 0; n < roots.size(); ++n) graph.nodes[n].interval = roots[n].first;
  std::vector<NodeAccumulator> acc(roots.size());

  // Faces of each region's cell complex: the clipped pieces (area, centroid, integral of f).
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const PolyPoint corners[3] = {{P[tri[0]], f[tri[0]]}, {P[tri[1]], f[tri[1]]}, {P[tri[2]], f[tri[2]]}};
    for (std::uint32_t k = first[t]; k <= last[t]; ++k) {
      auto& a = acc[piece_node[piece(t, k)]];
      ++a.faces;
      if (first[t] == last[t]) {
        a.add_polygon(corners, 3);
        continue;
      }
      PolyPoint buf0[8], buf1[8];
      int n = 3;
      std::copy(corners, corners + 3, buf0);
      const PolyPoint* poly = buf0;
      if (k > first[t]) {
        n = clip(poly, n, buf1, levels[k - 1], true);
        poly = buf1;
      }
      if (k < last[t]) {
        PolyPoint* out = poly == buf0 ? buf1 : buf0;
        n = clip(poly, n, out, levels[k], false);
        poly = out;
      }
      a.add_polygon(poly, n);
    }
  }

  // Original vertices.
  std::vector<NodeId> vertex_node(nv, kNone);
  for (std::size_t t = 0; t < nt; ++t)
    for (auto v : mesh.triangles[t])
      if (vertex_node[v] == kNone) vertex_node[v] = piece_node[piece(t, interval[v])];
  for (std::size_t v = 0; v < nv; ++v) {
    if (vertex_node[v] == kNone) continue;  // unreferenced vertex
    auto& a = acc[vertex_node[v]];
    ++a.v;
    a.add_value(f[v]);
    graph.nodes[vertex_node[v]].mesh_vertices.push_back(VertexId(v));
  }

  // Edge pieces and crossing points (a crossing is a vertex of the regions on both sides).
  std::vector<std::uint32_t> cross_offset(ne + 1);
  std::size_t crossings = 0;
  for (std::size_t e = 0; e < ne; ++e) {
    const auto [lo, hi] = edge_range(e);
    const auto t0 = edges.faces[e][0];
    cross_offset[e] = std::uint32_t(crossings);
    crossings += hi - lo;
    if (crossings >= kNone) checked_count(crossings, "level crossings", mesh);
    for (std::uint32_t k = lo; k <= hi; ++k) ++acc[piece_node[piece(t0, k)]].e;
    for (std::uint32_t j = lo; j < hi; ++j) {
      ++acc[piece_node[piece(t0, j)]].v;
      ++acc[piece_node[piece(t0, j + 1)]].v;
    }
  }
  cross_offset[ne] = std::uint32_t(crossings);
  std::vector<std::uint32_t> cross_edge(crossings);
  for (std::size_t e = 0; e < ne; ++e)
    for (auto c = cross_offset[e]; c < cross_offset[e + 1]; ++c) cross_edge[c] = std::uint32_t(e);
  auto crossing = [&](std::uint32_t e, std::uint32_t j) { return cross_offset[e] + (j - edge_range(e).first); };

  // Contour segments. In a face (CCW from outside) crossed by level j, exactly one directed edge
  // goes up through j and one goes down; the segment runs from the down crossing to the up
  // crossing, which keeps the upper region on its left seen from outside. Each crossing starts
  // exactly one segment, so the contours are the cycles of `next`.
  std::vector<std::uint32_t> next(crossings, kNone);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    for (std::uint32_t j = first[t]; j < last[t]; ++j) {
      int up = -1, down = -1;
      for (int i = 0; i < 3; ++i) {
        const auto ia = interval[tri[i]], ib = interval[tri[(i + 1) % 3]];
        if (ia <= j && j < ib) up = i;
        else if (ib <= j && j < ia) down = i;
      }
      const auto from = crossing(edges.face_edges[t][down], j);
      const auto to = crossing(edges.face_edges[t][up], j);
      if (next[from] != kNone) {
        std::ostringstream msg;
        msg << mesh_label(mesh) << ": inconsistent face orientation near face " << t;
        throw MeshError(msg.str());
      }
      next[from] = to;
      ++acc[piece_node[piece(t, j)]].e;
      ++acc[piece_node[piece(t, j + 1)]].e;
    }
  }

  auto crossing_point = [&](std::uint32_t c, char& at_vertex) {
    const auto e = cross_edge[c];
    const auto j = edge_range(e).first + (c - cross_offset[e]);
    VertexId a = edges.ends[e][0], b = edges.ends[e][1];
    if (interval[a] > interval[b]) std::swap(a, b);
    const double level = levels[j];
    at_vertex = f[b] == level;
    if (at_vertex) return P[b];
    const double s = (level - f[a]) / (f[b] - f[a]);
    return P[a] * (1 - s) + P[b] * s;
  };

  std::vector<ArcDraft> drafts;
  std::vector<char> visited(crossings, 0);
  for (std::uint32_t c0 = 0; c0 < crossings; ++c0) {
    if (visited[c0]) continue;
    const auto e0 = cross_edge[c0];
    const auto j = edge_range(e0).first + (c0 - cross_offset[e0]);
    ArcDraft d;
    d.level = j;
    d.first = c0;
    d.arc.level = j;
    d.arc.lower = piece_node[piece(edges.faces[e0][0], j)];
    d.arc.upper = piece_node[piece(edges.faces[e0][0], j + 1)];
    std::uint32_t c = c0;
    do {
      if (next[c] == kNone) {
        std::ostringstream msg;
        msg << mesh_label(mesh) << ": a contour of level " << levels[j] << " ends at edge ("
            << edges.ends[cross_edge[c]][0] << ", " << edges.ends[cross_edge[c]][1]
            << "); the mesh is not a closed oriented 2-manifold";
        throw MeshError(msg.str());
      }
      visited[c] = 1;
      char at_vertex = 0;
      const Vec3 p = crossing_point(c, at_vertex);
      // A contour through a mesh vertex meets it from several edges: keep one point.
      if (d.arc.polyline.empty() || p != d.arc.polyline.back()) {
        d.arc.polyline.push_back(p);
        d.at_vertex.push_back(at_vertex);
      }
      c = next[c];
    } while (c != c0);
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
    drafts.push_back(std::move(d));
  }
  std::sort(drafts.begin(), drafts.end(), [](const ArcDraft& x, const ArcDraft& y) {
    return x.level != y.level ? x.level < y.level : x.first < y.first;
  });

  graph.arcs.reserve(drafts.size());
  for (std::size_t i = 0; i < drafts.size(); ++i) {
    const auto& arc = drafts[i].arc;
    graph.nodes[arc.lower].boundary.push_back(ArcId(i));
    graph.nodes[arc.upper].boundary.push_back(ArcId(i));
    acc[arc.lower].add_value(levels[arc.level]);
    acc[arc.upper].add_value(levels[arc.level]);
  }

  for (std::size_t n = 0; n < graph.nodes.size(); ++n) {
    Region& region = graph.nodes[n];
    const auto& a = acc[n];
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
      for (const auto& p : region.vertices) sum += p;
      region.barycenter = region.vertices.empty() ? Vec3{} : sum / double(region.vertices.size());
      region.f_mean = 0.5 * (a.f_min + a.f_max);
    }
    const long long chi = a.v - a.e + a.faces;
    region.euler_characteristic = int(chi);
    region.genus = int((2 - chi - static_cast<long long>(region.boundary.size())) / 2);
  }
  for (auto& d : drafts) graph.arcs.push_back(std::move(d.arc));

  if (index) {
    index->vertex_interval = std::move(interval);
    index->face_first = std::move(first);
    index->piece_offset = std::move(offset);
    index->piece_node = std::move(piece_node);
  }
  return graph;
}

}  // namespace sfx::detail
