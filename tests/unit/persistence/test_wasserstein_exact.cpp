// The Wasserstein distance is exact: it equals an independent dense Hungarian method on the
// augmented (n + m)-square matrix (written here from the definition) on diagrams of 5-50
// points, and Hera's auction run with relative error 0.01 lies within that error above it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <hera/wasserstein/wasserstein.h>

#include <sfx/persistence/distances.hpp>

#include "unit/persistence/random_diagrams.hpp"

namespace {

const double inf = std::numeric_limits<double>::infinity();
using Pairs = std::vector<std::pair<double, double>>;

// L_q norm of (dx, dy), straight from the definition (fine for the magnitudes used here).
double norm(double dx, double dy, double q) {
  dx = std::fabs(dx);
  dy = std::fabs(dy);
  if (std::isinf(q)) return std::max(dx, dy);
  return std::pow(std::pow(dx, q) + std::pow(dy, q), 1 / q);
}

// Minimum-cost perfect assignment of a dense square matrix (Kuhn–Munkres with row and column
// labels, rows inserted one at a time along a shortest alternating path): O(size^3).
double assignment_cost(const std::vector<double>& cost, std::size_t size) {
  std::vector<double> label_row(size, 0), label_col(size, 0), slack(size);
  std::vector<int> row_of(size, -1), col_of(size, -1), parent(size);
  std::vector<char> in_tree(size);
  for (std::size_t start = 0; start < size; ++start) {
    std::fill(in_tree.begin(), in_tree.end(), 0);
    std::vector<std::size_t> tree_rows{start};
    for (std::size_t c = 0; c < size; ++c) {
      slack[c] = cost[start * size + c] - label_row[start] - label_col[c];
      parent[c] = static_cast<int>(start);
    }
    std::size_t free_col = size;
    while (free_col == size) {
      std::size_t best = size;
      for (std::size_t c = 0; c < size; ++c)
        if (!in_tree[c] && (best == size || slack[c] < slack[best])) best = c;
      const double delta = slack[best];
      // Move the labels so that `best` becomes tight, keeping the tree's edges tight.
      for (const std::size_t r : tree_rows) label_row[r] += delta;
      for (std::size_t c = 0; c < size; ++c) {
        if (in_tree[c])
          label_col[c] -= delta;
        else
          slack[c] -= delta;
      }
      in_tree[best] = 1;
      if (row_of[best] < 0) {
        free_col = best;
        break;
      }
      const std::size_t r = static_cast<std::size_t>(row_of[best]);
      tree_rows.push_back(r);
      for (std::size_t c = 0; c < size; ++c) {
        if (in_tree[c]) continue;
        const double reduced = cost[r * size + c] - label_row[r] - label_col[c];
        if (reduced < slack[c]) {
          slack[c] = reduced;
          parent[c] = static_cast<int>(r);
        }
      }
    }
    // Flip the alternating path ending at the free column.
    for (std::size_t c = free_col;;) {
      const std::size_t r = static_cast<std::size_t>(parent[c]);
      const int previous = col_of[r];
      row_of[c] = static_cast<int>(r);
      col_of[r] = static_cast<int>(c);
      if (previous < 0) break;
      c = static_cast<std::size_t>(previous);
    }
  }
  double total = 0;
  for (std::size_t r = 0; r < size; ++r) total += cost[r * size + static_cast<std::size_t>(col_of[r])];
  return total;
}

// W_p with L_q ground norm: a_i ↔ b_j at c(a_i, b_j)^p, a point ↔ the diagonal at its L_q
// distance to it, ((y − x)/2)·2^(1/q), to the p; cornerlines matched in sorted order.
double reference_wasserstein(const sfx::SizeFunction& a, const sfx::SizeFunction& b, double p, double q) {
  Pairs pa, pb;
  std::vector<double> la, lb;
  auto split = [](const sfx::SizeFunction& sf, Pairs& points, std::vector<double>& lines) {
    for (const auto& pt : sfx::testing::to_pairs(sf)) {
      if (std::isinf(pt.second))
        lines.push_back(pt.first);
      else if (pt.first != pt.second)
        points.push_back(pt);
    }
  };
  split(a, pa, la);
  split(b, pb, lb);
  if (la.size() != lb.size()) return inf;
  std::sort(la.begin(), la.end());
  std::sort(lb.begin(), lb.end());
  double line_cost = 0;
  for (std::size_t k = 0; k < la.size(); ++k) line_cost += std::pow(std::fabs(la[k] - lb[k]), p);
  const double to_diag = std::isinf(q) ? 1 : std::pow(2.0, 1 / q);
  const std::size_t n = pa.size(), m = pb.size(), size = n + m;
  std::vector<double> cost(size * size, 0);
  for (std::size_t i = 0; i < size; ++i)
    for (std::size_t j = 0; j < size; ++j) {
      if (i < n && j < m)
        cost[i * size + j] = std::pow(norm(pa[i].first - pb[j].first, pa[i].second - pb[j].second, q), p);
      else if (i < n)
        cost[i * size + j] = std::pow((pa[i].second - pa[i].first) / 2 * to_diag, p);
      else if (j < m)
        cost[i * size + j] = std::pow((pb[j].second - pb[j].first) / 2 * to_diag, p);
    }
  return std::pow(assignment_cost(cost, size) + line_cost, 1 / p);
}

// Like a size function: births over [0, 1], mostly small persistence, a few large points; some
// repeated points and cornerlines.
sfx::SizeFunction size_function_like(std::mt19937_64& rng, std::size_t points, std::size_t lines) {
  std::uniform_real_distribution<double> unit(0, 1);
  sfx::SizeFunction sf;
  for (std::size_t k = 0; k < points; ++k) {
    const double x = unit(rng), u = unit(rng);
    sf.cornerpoints.push_back({x, x + 0.6 * u * u * u + 1e-3, rng() % 6 == 0 ? 2u : 1u});
  }
  for (std::size_t k = 0; k < lines; ++k) sf.cornerlines.push_back({0.1 * unit(rng), 1});
  return sf;
}

Pairs hera_input(const sfx::SizeFunction& sf) { return sfx::testing::to_pairs(sf); }

}  // namespace

TEST_CASE("Wasserstein distance equals an independent Hungarian method at 5-50 points",
          "[persistence][wasserstein][exact]") {
  std::mt19937_64 rng(61);
  const double ps[] = {1.0, 2.0, 3.0};
  const double qs[] = {inf, 1.0, 2.0};
  for (int trial = 0; trial < 240; ++trial) {
    const std::size_t na = 5 + static_cast<std::size_t>(rng() % 46), nb = 5 + static_cast<std::size_t>(rng() % 46);
    const std::size_t lines = 1 + rng() % 2;
    sfx::SizeFunction a, b;
    if (trial % 3 == 2) {  // coarse grid: ties everywhere, points on the diagonal, repeats
      a = sfx::testing::random_diagram(rng, na, 1, true, true, true, lines);
      b = sfx::testing::random_diagram(rng, nb, 1, true, true, true, lines);
      b.cornerlines = a.cornerlines;
      for (auto& l : b.cornerlines) l.x += 0.25;
    } else {
      a = size_function_like(rng, na, lines);
      b = size_function_like(rng, nb, lines);
    }
    const double p = ps[trial % 3], q = qs[(trial / 3) % 3];
    sfx::WassersteinOptions options;
    options.internal_p = q;
    const double ours = sfx::wasserstein_distance(a, b, p, options);
    const double expected = reference_wasserstein(a, b, p, q);
    INFO("trial " << trial << " (" << na << " and " << nb << " points) p " << p << " q " << q);
    REQUIRE(ours == Approx(expected).epsilon(1e-12));
    REQUIRE(sfx::wasserstein_distance(b, a, p, options) == Approx(expected).epsilon(1e-12));
  }
}

TEST_CASE("Hera's auction with relative error 0.01 lies within it above the Wasserstein distance",
          "[persistence][wasserstein][peers]") {
  std::mt19937_64 rng(62);
  for (int trial = 0; trial < 120; ++trial) {
    const std::size_t na = 5 + static_cast<std::size_t>(rng() % 46), nb = 5 + static_cast<std::size_t>(rng() % 46);
    const sfx::SizeFunction a = size_function_like(rng, na, 1), b = size_function_like(rng, nb, 1);
    const double p = 1 + trial % 2;
    hera::AuctionParams<double> params;
    params.wasserstein_power = p;
    params.delta = 0.01;
    const double hera = hera::wasserstein_dist(hera_input(a), hera_input(b), params);
    const double ours = sfx::wasserstein_distance(a, b, p);
    INFO("trial " << trial << " p " << p << ": sfx " << ours << ", Hera " << hera);
    REQUIRE(hera >= ours * (1 - 1e-12));
    REQUIRE(hera <= ours * 1.01 * (1 + 1e-12));
  }
}

TEST_CASE("Wasserstein distance: diagrams far closer than their persistence at large p", "[persistence][wasserstein]") {
  // In units of the largest diagonal cost the terms (2e-6)^100 underflow to 0; the distance must
  // still be the exact 1e-6 · 2^(1/100) (two points each moved by 1e-6 in the max-norm).
  sfx::SizeFunction a, b;
  a.cornerpoints = {{0, 1, 1}, {0.25, 0.75, 1}};
  b.cornerpoints = {{1e-6, 1 + 1e-6, 1}, {0.25 - 1e-6, 0.75, 1}};
  CHECK(sfx::wasserstein_distance(a, b, 100) == Approx(1e-6 * std::pow(2.0, 0.01)).epsilon(1e-9));
  CHECK(sfx::wasserstein_distance(a, b, 1) == Approx(2e-6).epsilon(1e-9));
  // Identical diagrams: 0 at every p, whatever the scale.
  CHECK(sfx::wasserstein_distance(a, a, 100) == 0);
  CHECK(sfx::wasserstein_distance(a, a, 1) == 0);
}

TEST_CASE("Wasserstein distance stays exact when the diagrams nearly coincide", "[persistence][wasserstein][exact]") {
  // The optimum is far below the diagonal costs: an algorithm that compares pairs through
  // differences of those costs (gains c^p − diag − diag) loses the small terms to rounding.
  std::mt19937_64 rng(63);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int trial = 0; trial < 120; ++trial) {
    const double shift = std::pow(10.0, -2.0 - trial % 7);  // 1e-2 .. 1e-8
    const sfx::SizeFunction a = size_function_like(rng, 5 + static_cast<std::size_t>(rng() % 30), 1);
    sfx::SizeFunction b = a;
    for (auto& pt : b.cornerpoints) {
      pt.x += shift * unit(rng);
      pt.y = std::max(pt.x, pt.y + shift * unit(rng));
    }
    for (auto& l : b.cornerlines) l.x += shift * unit(rng);
    const double p = trial % 3 == 0 ? 1.0 : (trial % 3 == 1 ? 2.0 : 3.0);
    const double expected = reference_wasserstein(a, b, p, inf);
    INFO("trial " << trial << " shift " << shift << " p " << p);
    REQUIRE(sfx::wasserstein_distance(a, b, p) == Approx(expected).epsilon(1e-11));
  }
}
