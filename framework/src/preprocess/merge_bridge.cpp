// Closest vertex pairs and bridge hulls of `components: {policy: merge-by-hull}` (see
// merge_bridge.hpp). CGAL kd-tree (Spatial_searching) and convex_hull_3; no boolean operation.
#include "preprocess/merge_bridge.hpp"

#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <tuple>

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

}  // namespace sfx::detail
