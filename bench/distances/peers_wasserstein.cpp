// Hera's Wasserstein distance (its own translation unit: its headers include their siblings by
// bare name and clash with the bottleneck ones) and the exact reference of bench_distances.
#include "peers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <hera/wasserstein/wasserstein.h>

namespace bench {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool has_finite_off_diagonal(const Diagram& d) {
  return std::any_of(d.begin(), d.end(),
                     [](const auto& pt) { return std::isfinite(pt.second) && pt.first != pt.second; });
}

// Cornerlines (x, +inf) matched in sorted order: optimal for a convex cost on a line, and the
// convention of sfx and Hera alike. +inf if the counts differ.
double line_cost(const Diagram& a, const Diagram& b, double p) {
  std::vector<double> la, lb;
  for (const auto& pt : a)
    if (std::isinf(pt.second)) la.push_back(pt.first);
  for (const auto& pt : b)
    if (std::isinf(pt.second)) lb.push_back(pt.first);
  if (la.size() != lb.size()) return kInf;
  std::sort(la.begin(), la.end());
  std::sort(lb.begin(), lb.end());
  double cost = 0;
  for (std::size_t k = 0; k < la.size(); ++k) cost += std::pow(std::fabs(la[k] - lb[k]), p);
  return cost;
}

}  // namespace

double hera_wasserstein(const Diagram& a, const Diagram& b, double p, double delta) {
  hera::AuctionParams<double> params;
  params.wasserstein_power = p;
  params.internal_p = hera::get_infinity<double>();
  params.delta = delta;
  // Hera 1.0's auction hangs when one side has finite off-diagonal points and the other only
  // points at infinity: such pairs get the finite part and the lines separately.
  if (has_finite_off_diagonal(a) != has_finite_off_diagonal(b)) {
    Diagram fa, fb;
    for (const auto& pt : a)
      if (std::isfinite(pt.second)) fa.push_back(pt);
    for (const auto& pt : b)
      if (std::isfinite(pt.second)) fb.push_back(pt);
    return std::pow(line_cost(a, b, p) + hera::wasserstein_cost(fa, fb, params), 1 / p);
  }
  return hera::wasserstein_dist(a, b, params);
}

double exact_wasserstein(const Diagram& a, const Diagram& b, double p) {
  const double lines = line_cost(a, b, p);
  if (std::isinf(lines)) return lines;
  Diagram fa, fb;
  for (const auto& pt : a)
    if (std::isfinite(pt.second) && pt.first != pt.second) fa.push_back(pt);
  for (const auto& pt : b)
    if (std::isfinite(pt.second) && pt.first != pt.second) fb.push_back(pt);
  // The augmented square matrix: row i < n is a_i, row n + j the diagonal copy of b_j; column
  // j < m is b_j, column m + i the diagonal copy of a_i. Diagonal to diagonal costs 0.
  const std::size_t n = fa.size(), m = fb.size(), size = n + m;
  std::vector<double> cost(size * size, 0.0);
  for (std::size_t i = 0; i < size; ++i)
    for (std::size_t j = 0; j < size; ++j) {
      double c = 0;
      if (i < n && j < m)
        c = std::max(std::fabs(fa[i].first - fb[j].first), std::fabs(fa[i].second - fb[j].second));
      else if (i < n)
        c = (fa[i].second - fa[i].first) / 2;
      else if (j < m)
        c = (fb[j].second - fb[j].first) / 2;
      cost[i * size + j] = std::pow(c, p);
    }
  // Hungarian method (rows added one by one, Dijkstra with potentials over all columns): O(size^3).
  std::vector<double> row_pot(size + 1, 0), col_pot(size + 1, 0), slack(size + 1);
  std::vector<std::size_t> owner(size + 1, 0), previous(size + 1, 0);  // column 0 is a sentinel
  std::vector<bool> seen(size + 1);
  for (std::size_t row = 1; row <= size; ++row) {
    owner[0] = row;
    std::size_t col = 0;
    std::fill(slack.begin(), slack.end(), kInf);
    std::fill(seen.begin(), seen.end(), false);
    while (owner[col] != 0) {
      seen[col] = true;
      const std::size_t r = owner[col];
      double step = kInf;
      std::size_t next = 0;
      for (std::size_t c = 1; c <= size; ++c) {
        if (seen[c]) continue;
        const double reduced = cost[(r - 1) * size + (c - 1)] - row_pot[r] - col_pot[c];
        if (reduced < slack[c]) {
          slack[c] = reduced;
          previous[c] = col;
        }
        if (slack[c] < step) {
          step = slack[c];
          next = c;
        }
      }
      for (std::size_t c = 0; c <= size; ++c)
        if (seen[c]) {
          row_pot[owner[c]] += step;
          col_pot[c] -= step;
        } else {
          slack[c] -= step;
        }
      col = next;
    }
    while (col != 0) {
      const std::size_t back = previous[col];
      owner[col] = owner[back];
      col = back;
    }
  }
  double finite = 0;
  for (std::size_t c = 1; c <= size; ++c) finite += cost[(owner[c] - 1) * size + (c - 1)];
  return std::pow(finite + lines, 1 / p);
}

}  // namespace bench
