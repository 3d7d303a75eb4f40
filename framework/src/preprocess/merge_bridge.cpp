// Closest vertex pairs and bridge hulls of `components: {policy: merge-by-hull}` (see
// merge_bridge.hpp). CGAL kd-tree (Spatial_searching) and convex_hull_3; no boolean operation.
#include "preprocess/merge_bridge.hpp"

#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <tuple>

#include <sfx/error.hpp>

namespace sfx::detail {
namespace {

using SearchTraits = CGAL::Search_traits_3<PmpKernel>;
using NearestSearch = CGAL::Orthogonal_k_neighbor_search<SearchTraits>;
using KdTree = NearestSearch::Tree;

double squared(const PmpPoint& a, const PmpPoint& b) { return CGAL::to_double(CGAL::squared_distance(a, b)); }

}  // namespace

std::vector<ClosestPair> closest_vertex_pairs(const std::vector<std::vector<PmpPoint>>& components) {
  // Trees built on first use: a component that is always the smaller one of its pairs needs none.
  std::vector<std::unique_ptr<KdTree>> trees(components.size());
  auto tree_of = [&](std::size_t c) -> const KdTree& {
    if (!trees[c]) {
      trees[c] = std::make_unique<KdTree>(components[c].begin(), components[c].end());
      trees[c]->build();
    }
    return *trees[c];
  };
  std::vector<ClosestPair> pairs;
  for (std::size_t a = 0; a < components.size(); ++a)
    for (std::size_t b = a + 1; b < components.size(); ++b) {
      const bool a_queries = components[a].size() <= components[b].size();
      const std::vector<PmpPoint>& queries = a_queries ? components[a] : components[b];
      const KdTree& tree = tree_of(a_queries ? b : a);
      double best = std::numeric_limits<double>::infinity();
      PmpPoint from, to;
      for (const PmpPoint& query : queries) {
        const NearestSearch search(tree, query, 1);
        const auto nearest = search.begin();
        if (nearest == search.end() || !(nearest->second < best)) continue;
        best = nearest->second;
        from = query;
        to = nearest->first;
      }
      ClosestPair pair{a, b, std::sqrt(best), a_queries ? from : to, a_queries ? to : from};
      pairs.push_back(pair);
    }
  std::stable_sort(pairs.begin(), pairs.end(), [](const ClosestPair& x, const ClosestPair& y) {
    return std::tie(x.gap, x.a, x.b) < std::tie(y.gap, y.a, y.b);
  });
  return pairs;
}

std::vector<PmpPoint> points_near(const std::vector<PmpPoint>& points, const PmpPoint& centre, double radius,
                                  std::size_t min_count) {
  std::vector<PmpPoint> near;
  const double r2 = radius * radius;
  for (const PmpPoint& p : points)
    if (squared(p, centre) <= r2) near.push_back(p);
  if (near.size() >= min_count || near.size() == points.size()) return near;
  // Too few within the radius: the min_count nearest (ties broken by input order: reproducible).
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const std::size_t k = std::min(min_count, points.size());
  auto closer = [&](std::size_t i, std::size_t j) {
    return std::make_pair(squared(points[i], centre), i) < std::make_pair(squared(points[j], centre), j);
  };
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(), closer);
  near.clear();
  for (std::size_t i = 0; i < k; ++i) near.push_back(points[order[i]]);
  return near;
}

PmpMesh hull_of(const std::vector<PmpPoint>& points) {
  PmpMesh hull;
  if (points.size() < 4) return hull;
  CGAL::convex_hull_3(points.begin(), points.end(), hull);
  // Coplanar (or collinear) points give a flat polygon or less: no volume.
  if (hull.number_of_faces() < 4 || border_edge_count(hull) != 0) hull.clear();
  return hull;
}

namespace {

// The triangle of `soup` at vertex `at` whose centroid is nearest `towards` (ties: lowest index).
std::size_t face_towards(const PolygonSoup& soup, VertexId at, const Vec3& towards) {
  std::size_t best = soup.faces.size();
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    const auto& face = soup.faces[f];
    if (face.size() != 3 || std::find(face.begin(), face.end(), at) == face.end()) continue;
    const Vec3 c = (soup.vertices[face[0]] + soup.vertices[face[1]] + soup.vertices[face[2]]) / 3.0;
    const double d = norm(c - towards);
    if (d < best_d) {
      best_d = d;
      best = f;
    }
  }
  return best;
}

VertexId vertex_at(const PolygonSoup& soup, const PmpPoint& p) {
  const Vec3 target{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  VertexId best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < soup.vertices.size(); ++v) {
    const double d = norm(soup.vertices[v] - target);
    if (d < best_d) {
      best_d = d;
      best = static_cast<VertexId>(v);
    }
  }
  return best;
}

}  // namespace

PmpMesh tube_join(const PmpMesh& a, const PmpPoint& p, const PmpMesh& b, const PmpPoint& q,
                  const std::string& context) {
  PolygonSoup joined = cgal_to_soup(a, "");
  const PolygonSoup other = cgal_to_soup(b, "");
  const VertexId va = vertex_at(joined, p), vb = vertex_at(other, q);
  const std::size_t fa = face_towards(joined, va, other.vertices[vb]);
  const std::size_t fb = face_towards(other, vb, joined.vertices[va]);
  if (fa == joined.faces.size() || fb == other.faces.size())
    throw MeshError(context + "no triangle at the gap to join by a tube; use policy largest");
  const auto offset = static_cast<VertexId>(joined.vertices.size());
  const std::array<VertexId, 3> ta{joined.faces[fa][0], joined.faces[fa][1], joined.faces[fa][2]};
  const std::array<VertexId, 3> tb{other.faces[fb][0] + offset, other.faces[fb][1] + offset,
                                   other.faces[fb][2] + offset};
  joined.faces.erase(joined.faces.begin() + static_cast<std::ptrdiff_t>(fa));
  joined.vertices.insert(joined.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (std::size_t f = 0; f < other.faces.size(); ++f) {
    if (f == fb) continue;
    std::vector<VertexId> face = other.faces[f];
    for (VertexId& v : face) v += offset;
    joined.faces.push_back(std::move(face));
  }
  // a_i pairs with b_{(s - i) mod 3}: the two triangles face each other, so one of them is walked
  // backwards. The tube's triangles take over the removed faces' halfedges (a_i -> a_i+1 and
  // b_j -> b_j+1), so the orientation stays consistent and every edge has two faces.
  const auto pos = [&](VertexId v) { return joined.vertices[v]; };
  std::size_t shift = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < 3; ++s) {
    double length = 0;
    for (std::size_t i = 0; i < 3; ++i) length += norm(pos(ta[i]) - pos(tb[(s + 3 - i) % 3]));
    if (length < best) {
      best = length;
      shift = s;
    }
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const VertexId a0 = ta[i], a1 = ta[(i + 1) % 3];
    const VertexId b0 = tb[(shift + 3 - i) % 3], b1 = tb[(shift + 6 - i - 1) % 3];
    joined.faces.push_back({b0, a0, a1});
    joined.faces.push_back({b1, b0, a1});
  }
  return soup_to_cgal(joined, context);
}

}  // namespace sfx::detail
