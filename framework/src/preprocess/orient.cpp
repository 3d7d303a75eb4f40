// `orient` (alias `from-soup`): polygon soup -> consistently oriented manifold soup.
//
// 1. Vertices closer than merge_tolerance x bbox diagonal are merged (grid hash with cells of
//    that size, looking into the 27 cells around each vertex: O(n)). The first vertex of a cluster
//    is its representative, so the result does not depend on hashing order.
// 2. Faces that repeat a vertex after merging are removed (consecutive repeats in polygons are
//    collapsed first), then faces over an already seen vertex set, then unused vertices.
// 3. CGAL's orient_polygon_soup orients each connected piece consistently; it duplicates the
//    vertices of non-manifold edges and vertices, which turns them into borders.
// 4. With `outward`, each component with negative signed volume (about its centroid) is flipped.
// faces_reoriented counts the faces whose final orientation differs from the input's.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <sfx/error.hpp>
#include <unordered_map>
#include <unordered_set>

#include "core/union_find.hpp"
#include "preprocess/steps.hpp"

namespace sfx::detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9e3779b97f4a7c15ull;
    h ^= static_cast<std::uint64_t>(k.y) * 0xc2b2ae3d27d4eb4full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.z) * 0x165667b19e3779f9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};
struct PointHash {
  std::size_t operator()(const Vec3& p) const {
    const std::hash<double> h;
    return h(p.x) * 31 * 31 + h(p.y) * 31 + h(p.z);
  }
};

// Representative of each vertex (itself or an earlier vertex within `tolerance`).
std::vector<VertexId> merge_map(const std::vector<Vec3>& vertices, double tolerance) {
  std::vector<VertexId> rep(vertices.size());
  if (tolerance <= 0) {
    std::unordered_map<Vec3, VertexId, PointHash> first;
    first.reserve(vertices.size());
    for (std::size_t v = 0; v < vertices.size(); ++v)
      rep[v] = first.emplace(vertices[v], static_cast<VertexId>(v)).first->second;
    return rep;
  }
  Vec3 lo = vertices.front();
  for (const Vec3& p : vertices) lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
  auto cell_of = [&](const Vec3& p) {
    return CellKey{static_cast<std::int64_t>(std::floor((p.x - lo.x) / tolerance)),
                   static_cast<std::int64_t>(std::floor((p.y - lo.y) / tolerance)),
                   static_cast<std::int64_t>(std::floor((p.z - lo.z) / tolerance))};
  };
  std::unordered_map<CellKey, std::vector<VertexId>, CellHash> grid;
  grid.reserve(vertices.size());
  const double tol2 = tolerance * tolerance;
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    const Vec3& p = vertices[v];
    const CellKey c = cell_of(p);
    VertexId found = static_cast<VertexId>(v);
    for (std::int64_t dx = -1; dx <= 1 && found == v; ++dx)
      for (std::int64_t dy = -1; dy <= 1 && found == v; ++dy)
        for (std::int64_t dz = -1; dz <= 1 && found == v; ++dz) {
          const auto it = grid.find({c.x + dx, c.y + dy, c.z + dz});
          if (it == grid.end()) continue;
          for (VertexId r : it->second) {
            const Vec3 d = vertices[r] - p;
            if (dot(d, d) <= tol2) {
              found = r;
              break;
            }
          }
        }
    rep[v] = found;
    if (found == v) grid[c].push_back(found);
  }
  return rep;
}

// True if `after` (same vertex cycle up to rotation or reversal) runs the other way round.
bool reversed(const std::vector<VertexId>& before, const std::vector<VertexId>& after) {
  const std::size_t k = before.size();
  const auto at = std::find(after.begin(), after.end(), before[0]);
  if (at == after.end() || k < 3) return false;
  const std::size_t i = static_cast<std::size_t>(at - after.begin());
  return after[(i + 1) % k] != before[1];
}

// 1. Replaces every vertex by its representative; returns how many vertices were merged away.
std::size_t merge_vertices(PolygonSoup& soup, double tolerance) {
  const std::vector<VertexId> rep = merge_map(soup.vertices, tolerance);
  std::size_t merged = 0;
  for (std::size_t v = 0; v < rep.size(); ++v) merged += rep[v] != v;
  for (auto& f : soup.faces)
    for (VertexId& v : f) v = rep[v];
  return merged;
}

struct FacesRemoved {
  std::size_t degenerate = 0, duplicates = 0;
};

// 2. Collapses repeated consecutive vertices, then drops faces that still repeat a vertex and
// (with remove_duplicate_faces) faces over a vertex set already seen; face lines follow.
FacesRemoved remove_bad_faces(PolygonSoup& soup, const Params& params) {
  FacesRemoved removed;
  std::unordered_set<std::string> seen;
  std::vector<std::vector<VertexId>> faces;
  std::vector<std::size_t> lines;
  faces.reserve(soup.faces.size());
  std::vector<VertexId> key;
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    std::vector<VertexId> face;
    face.reserve(soup.faces[f].size());
    for (VertexId v : soup.faces[f])
      if (face.empty() || face.back() != v) face.push_back(v);
    while (face.size() > 1 && face.back() == face.front()) face.pop_back();
    key = face;
    std::sort(key.begin(), key.end());
    if (face.size() < 3 || std::adjacent_find(key.begin(), key.end()) != key.end()) {
      ++removed.degenerate;
      continue;
    }
    if (params.get_bool("remove_duplicate_faces") &&
        !seen.emplace(reinterpret_cast<const char*>(key.data()), key.size() * sizeof(VertexId)).second) {
      ++removed.duplicates;
      continue;
    }
    faces.push_back(std::move(face));
    if (f < soup.face_lines.size()) lines.push_back(soup.face_lines[f]);
  }
  soup.faces = std::move(faces);
  if (!soup.face_lines.empty()) soup.face_lines = std::move(lines);
  return removed;
}

struct Orientation {
  bool manifold = true;
  std::size_t duplicated = 0;    // vertices CGAL added to separate non-manifold edges or vertices
  std::vector<VertexId> origin;  // per vertex after orienting: the vertex it was copied from (or itself)
};

// 3. Orients each connected piece consistently (CGAL). Duplicated points are appended; each is
// mapped back to its original (coordinates are unique after merging) and inherits its line.
Orientation orient_pieces(PolygonSoup& soup) {
  const std::size_t n_before = soup.vertices.size();
  std::vector<Kernel::Point_3> points;
  points.reserve(soup.vertices.size());
  for (const Vec3& p : soup.vertices) points.emplace_back(p.x, p.y, p.z);
  Orientation o;
  o.manifold = CGAL::Polygon_mesh_processing::orient_polygon_soup(points, soup.faces);
  o.duplicated = points.size() - n_before;
  o.origin.resize(points.size());
  std::iota(o.origin.begin(), o.origin.end(), VertexId(0));
  if (points.size() > n_before) {
    std::unordered_map<Vec3, VertexId, PointHash> index;
    for (std::size_t v = 0; v < n_before; ++v) index.emplace(soup.vertices[v], static_cast<VertexId>(v));
    for (std::size_t v = n_before; v < points.size(); ++v) {
      const Vec3 p{points[v].x(), points[v].y(), points[v].z()};
      soup.vertices.push_back(p);
      const auto it = index.find(p);
      o.origin[v] = it == index.end() ? static_cast<VertexId>(v) : it->second;
    }
    if (!soup.vertex_lines.empty())
      for (std::size_t v = n_before; v < points.size(); ++v)
        soup.vertex_lines.push_back(soup.vertex_lines[o.origin[v]]);
    soup.normals.clear();
  }
  return o;
}

// 4. Flips the components whose signed volume about their centroid is negative; returns how many.
std::size_t flip_inward_components(PolygonSoup& soup) {
  std::size_t flipped = 0;
  UnionFind parts(soup.vertices.size());
  for (const auto& f : soup.faces)
    for (std::size_t i = 1; i < f.size(); ++i) parts.unite(f[0], f[i]);
  std::map<std::size_t, std::vector<std::size_t>> members;  // root -> faces (ordered: deterministic)
  for (std::size_t f = 0; f < soup.faces.size(); ++f) members[parts.find(soup.faces[f][0])].push_back(f);
  for (const auto& [root, fs] : members) {
    Vec3 c{0, 0, 0};
    std::size_t n = 0;
    for (std::size_t f : fs)
      for (VertexId v : soup.faces[f]) {
        c += soup.vertices[v];
        ++n;
      }
    c = c / static_cast<double>(n);
    double volume6 = 0;
    for (std::size_t f : fs) {
      const auto& face = soup.faces[f];
      for (std::size_t i = 1; i + 1 < face.size(); ++i)  // fan: exact for planar polygons
        volume6 += dot(soup.vertices[face[0]] - c, cross(soup.vertices[face[i]] - c, soup.vertices[face[i + 1]] - c));
    }
    if (volume6 < 0) {
      for (std::size_t f : fs) std::reverse(soup.faces[f].begin(), soup.faces[f].end());
      ++flipped;
    }
  }
  return flipped;
}

// Faces whose final orientation (seen through the original vertices) differs from `before`.
std::size_t count_reoriented(const std::vector<std::vector<VertexId>>& before,
                             const std::vector<std::vector<VertexId>>& after, const std::vector<VertexId>& origin) {
  std::size_t reoriented = 0;
  std::vector<VertexId> mapped;
  for (std::size_t f = 0; f < after.size(); ++f) {
    mapped.clear();
    for (VertexId v : after[f]) mapped.push_back(origin[v]);
    reoriented += reversed(before[f], mapped);
  }
  return reoriented;
}

}  // namespace

PolygonSoup orient_soup(PolygonSoup soup, const Params& params, StepReport& report) {
  const std::string context = step_context(soup, "orient");
  require_mesh_soup(soup, context);
  const double diagonal = bbox_diagonal(soup.vertices);
  // Below 1e-15 of the diagonal the grid cells would overflow 64-bit indices: exact merging.
  const double relative = params.get_real("merge_tolerance");
  const double tolerance = relative < 1e-15 ? 0.0 : relative * diagonal;

  const std::size_t merged = merge_vertices(soup, tolerance);
  const FacesRemoved removed = remove_bad_faces(soup, params);
  const std::size_t unused = remove_unreferenced_vertices(soup);
  if (soup.faces.empty())
    throw MeshError(context + "no face is left after removing " + std::to_string(removed.degenerate) +
                    " degenerate faces (merge_tolerance " + format_param_value(params.get_real("merge_tolerance")) +
                    " of the bounding-box diagonal; lower it)");

  const std::vector<std::vector<VertexId>> before = soup.faces;
  const Orientation orientation = orient_pieces(soup);
  const std::size_t components_flipped = params.get_bool("outward") ? flip_inward_components(soup) : 0;
  const std::size_t reoriented = count_reoriented(before, soup.faces, orientation.origin);

  report.changes["vertices_merged"] = static_cast<double>(merged);
  report.changes["degenerate_faces_removed"] = static_cast<double>(removed.degenerate);
  report.changes["duplicate_faces_removed"] = static_cast<double>(removed.duplicates);
  report.changes["unreferenced_vertices_removed"] = static_cast<double>(unused - merged);
  report.changes["vertices_duplicated"] = static_cast<double>(orientation.duplicated);
  report.changes["faces_reoriented"] = static_cast<double>(reoriented);
  report.changes["components_flipped_outward"] = static_cast<double>(components_flipped);
  if (!orientation.manifold)
    report.notes.push_back(std::to_string(orientation.duplicated) +
                           " vertices duplicated to separate non-manifold edges or vertices (they become borders)");
  if (merged)
    report.notes.push_back(std::to_string(merged) + " vertices merged within " + format_param_value(tolerance) +
                           " (merge_tolerance x bounding-box diagonal)");
  return soup;
}

}  // namespace sfx::detail
