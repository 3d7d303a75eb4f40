// Differential test of the matching distance against Hera's and GUDHI's exact bottleneck
// distances, and against brute force over all matchings for tiny diagrams.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>

#include <gudhi/Bottleneck.h>
#include <hera/bottleneck/bottleneck.h>

#include <sfx/persistence/distances.hpp>

#include "unit/persistence/random_diagrams.hpp"

using sfx::SizeFunction;

namespace {

// Largest coordinate magnitude: rounding of the diagonal cost, (y − x)/2 here and
// |x − (x + y)/2| in the peers, differs by a few ulps of it.
double coordinate_scale(const SizeFunction& a, const SizeFunction& b) {
  double s = 0;
  for (const auto* sf : {&a, &b}) {
    for (const auto& p : sf->cornerpoints) s = std::max({s, std::fabs(p.x), std::fabs(p.y)});
    for (const auto& l : sf->cornerlines) s = std::max(s, std::fabs(l.x));
  }
  return s;
}

// min over all bijections of the augmented diagrams of the max cost, by enumeration.
double brute_force_bottleneck(const SizeFunction& a, const SizeFunction& b) {
  std::vector<std::array<double, 3>> A, B;  // x, y, diagonal cost
  for (const auto& [x, y] : sfx::testing::to_pairs(a)) A.push_back({x, y, 0.5 * y - 0.5 * x});
  for (const auto& [x, y] : sfx::testing::to_pairs(b)) B.push_back({x, y, 0.5 * y - 0.5 * x});
  const std::size_t n = A.size(), m = B.size(), N = n + m;
  auto cost = [&](std::size_t i, std::size_t j) {
    if (i < n && j < m) return std::max(std::fabs(A[i][0] - B[j][0]), std::fabs(A[i][1] - B[j][1]));
    if (i < n) return A[i][2];
    if (j < m) return B[j][2];
    return 0.0;
  };
  std::vector<std::size_t> perm(N);
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double worst = 0;
    for (std::size_t i = 0; i < N; ++i) worst = std::max(worst, cost(i, perm[i]));
    best = std::min(best, worst);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

// Independent check of an exact bottleneck value d of the cornerpoints: the augmented
// diagrams have a perfect matching using only costs <= d, and none using only costs below d
// (Kuhn's algorithm on the expanded (n+m) x (n+m) graph).
bool is_exact_bottleneck(const SizeFunction& a, const SizeFunction& b, double d) {
  std::vector<std::pair<double, double>> A, B;
  for (const auto& p : a.cornerpoints)
    for (std::uint32_t k = 0; k < p.multiplicity; ++k) A.emplace_back(p.x, p.y);
  for (const auto& p : b.cornerpoints)
    for (std::uint32_t k = 0; k < p.multiplicity; ++k) B.emplace_back(p.x, p.y);
  const std::size_t n = A.size(), m = B.size(), N = n + m;
  auto cost = [&](std::size_t i, std::size_t j) {
    if (i < n && j < m) return std::max(std::fabs(A[i].first - B[j].first), std::fabs(A[i].second - B[j].second));
    if (i < n) return 0.5 * A[i].second - 0.5 * A[i].first;
    if (j < m) return 0.5 * B[j].second - 0.5 * B[j].first;
    return 0.0;
  };
  auto perfect = [&](double r) {
    std::vector<long> match(N, -1);
    std::vector<char> seen;
    std::function<bool(std::size_t)> augment = [&](std::size_t i) {
      for (std::size_t j = 0; j < N; ++j) {
        if (seen[j] || cost(i, j) > r) continue;
        seen[j] = 1;
        if (match[j] < 0 || augment(static_cast<std::size_t>(match[j]))) {
          match[j] = static_cast<long>(i);
          return true;
        }
      }
      return false;
    };
    for (std::size_t i = 0; i < N; ++i) {
      seen.assign(N, 0);
      if (!augment(i)) return false;
    }
    return true;
  };
  double below = -1;  // the largest cost smaller than d
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = 0; j < N; ++j)
      if (cost(i, j) < d) below = std::max(below, cost(i, j));
  return perfect(d) && (below < 0 || !perfect(below));
}

}  // namespace

TEST_CASE("matching distance equals brute force on tiny diagrams", "[persistence][matching]") {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 3000; ++trial) {
    SizeFunction a = sfx::testing::random_diagram(rng, rng() % 4, 1, trial % 2 == 0, trial % 3 == 0, true, 0);
    SizeFunction b = sfx::testing::random_diagram(rng, rng() % 4, 1, trial % 2 == 0, trial % 3 == 0, true, 0);
    // Keep the expanded problem small enough to enumerate.
    if (sfx::testing::to_pairs(a).size() + sfx::testing::to_pairs(b).size() > 8) continue;
    INFO("trial " << trial);
    REQUIRE(sfx::matching_distance(a, b) == brute_force_bottleneck(a, b));
  }
}

TEST_CASE("matching distance equals Hera and GUDHI exact bottleneck on 10000 pairs", "[persistence][matching][peers]") {
  std::mt19937_64 rng(12);
  int infinite = 0, zero = 0, gudhi_wrong = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    const auto pair = sfx::testing::random_pair(rng, trial, trial % 50 == 0 ? 80 : 25);
    auto pa = sfx::testing::to_pairs(pair.a), pb = sfx::testing::to_pairs(pair.b);
    const double ours = sfx::matching_distance(pair.a, pair.b);
    // GUDHI 3.7's exact mode can overestimate, differently in each argument order (an early exit
    // in Graph_matching::multi_augment; GUDHI/gudhi-devel PR #1367): take the better order.
    const double gudhi = std::min(Gudhi::persistence_diagram::bottleneck_distance(pa, pb, 0.0),
                                  Gudhi::persistence_diagram::bottleneck_distance(pb, pa, 0.0));
    // Hera refuses points on the diagonal (its file reader drops them): they count for nothing.
    auto off_diagonal = [](std::vector<std::pair<double, double>> d) {
      d.erase(std::remove_if(d.begin(), d.end(), [](const auto& p) { return p.first == p.second; }), d.end());
      return d;
    };
    auto ha = off_diagonal(pa), hb = off_diagonal(pb);
    const double hera = hera::bottleneckDistExact(ha, hb);
    const double tol = 1e-12 * coordinate_scale(pair.a, pair.b);
    INFO("trial " << trial << " (" << pair.kind << "): sfx " << ours << ", GUDHI " << gudhi << ", Hera " << hera);
    if (std::isinf(gudhi)) {
      REQUIRE(std::isinf(ours));
      REQUIRE(std::isinf(hera));
      ++infinite;
      continue;
    }
    REQUIRE(std::fabs(ours - hera) <= tol);
    if (std::fabs(ours - gudhi) > tol) {
      // Only ever an overestimate by GUDHI, and sfx's value is proven exact independently.
      SizeFunction fa = pair.a, fb = pair.b;
      fa.cornerlines.clear();
      fb.cornerlines.clear();
      REQUIRE(gudhi > ours);
      REQUIRE(is_exact_bottleneck(fa, fb, sfx::matching_distance(fa, fb)));
      ++gudhi_wrong;
      continue;
    }
    REQUIRE(ours == sfx::matching_distance(pair.b, pair.a));  // exactly symmetric
    if (std::string(pair.kind) == "identical") {
      REQUIRE(ours == 0.0);
      ++zero;
    }
  }
  CHECK(infinite > 100);
  CHECK(zero > 500);
  WARN("GUDHI overestimated " << gudhi_wrong << " of 10000 pairs (sfx and Hera agree, verified)");
  CHECK(gudhi_wrong < 100);
}
