// Matching, Hausdorff and Wasserstein distances: hand-computed examples, cornerline
// conventions, metric properties on random pairs, and input validation.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <sfx/error.hpp>
#include <sfx/persistence/distances.hpp>

#include "unit/persistence/random_diagrams.hpp"

using Catch::Matchers::Contains;
using sfx::SizeFunction;

namespace {

const double inf = std::numeric_limits<double>::infinity();

SizeFunction points(std::vector<sfx::Cornerpoint> pts, std::vector<sfx::Cornerline> lines = {}) {
  SizeFunction sf;
  sf.cornerpoints = std::move(pts);
  sf.cornerlines = std::move(lines);
  return sf;
}

double w(const SizeFunction& a, const SizeFunction& b, double p, double q = inf) {
  sfx::WassersteinOptions o;
  o.internal_p = q;
  return sfx::wasserstein_distance(a, b, p, o);
}

// Exact p-Wasserstein by enumeration of all bijections of the augmented diagrams.
double brute_force_wasserstein(const SizeFunction& a, const SizeFunction& b, double p) {
  auto pa = sfx::testing::to_pairs(a), pb = sfx::testing::to_pairs(b);
  const std::size_t n = pa.size(), m = pb.size(), N = n + m;
  auto cost = [&](std::size_t i, std::size_t j) {
    if (i < n && j < m) return std::max(std::fabs(pa[i].first - pb[j].first), std::fabs(pa[i].second - pb[j].second));
    if (i < n) return 0.5 * pa[i].second - 0.5 * pa[i].first;
    if (j < m) return 0.5 * pb[j].second - 0.5 * pb[j].first;
    return 0.0;
  };
  std::vector<std::size_t> perm(N);
  std::iota(perm.begin(), perm.end(), 0);
  double best = inf;
  do {
    double total = 0;
    for (std::size_t i = 0; i < N; ++i) total += std::pow(cost(i, perm[i]), p);
    best = std::min(best, total);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return std::pow(best, 1 / p);
}

}  // namespace

TEST_CASE("matching distance: hand-computed examples", "[persistence][matching]") {
  // Moving (0,4) to (1,4) costs 1; sending them to the diagonal would cost 2 and 1.5.
  CHECK(sfx::matching_distance(points({{0, 4, 1}}), points({{1, 4, 1}})) == 1);
  // Against nothing, a point goes to the diagonal at (y − x)/2.
  CHECK(sfx::matching_distance(points({{0, 4, 1}}), SizeFunction{}) == 2);
  CHECK(sfx::matching_distance(SizeFunction{}, SizeFunction{}) == 0);
  // (0,10) ↔ (0,10) for free, then (0,2) to the diagonal at 1.
  CHECK(sfx::matching_distance(points({{0, 2, 1}, {0, 10, 1}}), points({{0, 10, 1}})) == 1);
  // Two far apart points: matching them costs 3, diagonals cost 3 each: 3.
  CHECK(sfx::matching_distance(points({{0, 6, 1}}), points({{3, 9, 1}})) == 3);
  // The paper's Figure 8 situation: the distance is the cost of one point going to the
  // diagonal (b = (4, 7) has no partner), not of the matched pairs (0.5 each).
  CHECK(sfx::matching_distance(points({{0, 10, 1}, {4, 7, 1}}), points({{0.5, 9.5, 1}})) == 1.5);
  // Multiplicity: the second copy of (0,10) has no partner.
  CHECK(sfx::matching_distance(points({{0, 10, 2}}), points({{0, 10, 1}})) == 5);
  CHECK(sfx::matching_distance(points({{0, 10, 2}}), points({{0, 10, 1}, {0, 10, 1}})) == 0);
  // Points on the diagonal and zero multiplicities count for nothing.
  CHECK(sfx::matching_distance(points({{3, 3, 4}, {0, 1, 0}}), SizeFunction{}) == 0);
}

TEST_CASE("distances: large multiplicities are placed exactly, absurd ones are refused", "[persistence][matching]") {
  // 2^20 copies of (0, 1) against 2^20 - 1 copies of (0, 1.2): one copy goes to the diagonal (0.5),
  // the rest pair at 0.2.
  const std::uint32_t big = 1u << 20;
  const SizeFunction a = points({{0, 1, big}});
  const SizeFunction b = points({{0, 1.2, big - 1}});
  CHECK(sfx::matching_distance(a, b) == 0.5);
  CHECK(sfx::matching_distance(points({{0, 1, big}}), points({{0, 1.2, big}})) == Approx(0.2).epsilon(1e-15));
  // Beyond 2^24 units per size function (the reviewer's 2^31 + 2^31 - 1 wrapped a 32-bit offset
  // and crashed): a clear error naming the argument, for every distance.
  const SizeFunction absurd = points({{0, 1, 1u << 31}, {0, 1.2, (1u << 31) - 1}, {0, 10, 1}});
  const SizeFunction one = points({{0, 10, 1}});
  CHECK_THROWS_WITH(sfx::matching_distance(absurd, one),
                    Contains("first size function") && Contains("4294967296 cornerpoints counted with multiplicity"));
  CHECK_THROWS_WITH(sfx::matching_distance(one, absurd), Contains("second size function"));
  CHECK_THROWS_WITH(w(absurd, one, 1), Contains("4294967296"));
}

TEST_CASE("matching distance: a crossing where the greedy choice is wrong", "[persistence][matching]") {
  // a1 = (0,10) is within 1 of both b1 = (1,10) and b2 = (0,11); a2 = (1.5,11) is within 1 of
  // b1 only. Taking a1↔b1 first forces a2↔b2 (1.5); the optimum is a1↔b2, a2↔b1: 1.
  const SizeFunction a = points({{0, 10, 1}, {1.5, 11, 1}});
  const SizeFunction b = points({{1, 10, 1}, {0, 11, 1}});
  CHECK(sfx::matching_distance(a, b) == 1);
}

TEST_CASE("distances: cornerline conventions", "[persistence][cornerlines]") {
  const SizeFunction a = points({}, {{0, 1}, {5, 1}});
  const SizeFunction b = points({}, {{1, 1}, {3, 1}});
  // Sorted matching: 0↔1, 5↔3.
  CHECK(sfx::matching_distance(a, b) == 2);
  CHECK(sfx::hausdorff_distance(a, b) == 2);
  CHECK(w(a, b, 1) == 3);
  CHECK(w(a, b, 2) == Approx(std::sqrt(5.0)).epsilon(1e-15));
  // Multiplicities are units of the matching: {0, 0} vs {0, 4}.
  CHECK(sfx::matching_distance(points({}, {{0, 2}}), points({}, {{0, 1}, {4, 1}})) == 4);
  // Different number of components: infinite matching and Wasserstein distances, finite
  // Hausdorff (a set distance) as long as both have cornerlines.
  const SizeFunction c = points({}, {{1, 1}});
  CHECK(sfx::matching_distance(a, c) == inf);
  CHECK(w(a, c, 1) == inf);
  CHECK(sfx::hausdorff_distance(a, c) == 4);
  CHECK(sfx::hausdorff_distance(a, SizeFunction{}) == inf);
  // A cornerline never goes to a cornerpoint or to the diagonal.
  CHECK(sfx::matching_distance(points({{0, 1, 1}}), points({}, {{0, 1}})) == inf);
  // Lines and points combine with max (matching) and sum of powers (Wasserstein).
  const SizeFunction d = points({{0, 4, 1}}, {{0, 1}});
  const SizeFunction e = points({}, {{1.5, 1}});
  CHECK(sfx::matching_distance(d, e) == 2);
  CHECK(w(d, e, 1) == 3.5);
  CHECK(w(d, e, 2) == Approx(std::sqrt(4 + 2.25)).epsilon(1e-15));
}

TEST_CASE("Hausdorff distance: hand-computed examples", "[persistence][hausdorff]") {
  // As sets {(0,10)} == {(0,10)}: multiplicities are ignored.
  CHECK(sfx::hausdorff_distance(points({{0, 10, 2}}), points({{0, 10, 1}})) == 0);
  CHECK(sfx::hausdorff_distance(points({{0, 4, 1}}), SizeFunction{}) == 2);
  // (0,10) → (0.5,9.5) at 0.5, (4,7) → nearest is the diagonal at 1.5.
  CHECK(sfx::hausdorff_distance(points({{0, 10, 1}, {4, 7, 1}}), points({{0.5, 9.5, 1}})) == 1.5);
  // Two points of A both nearest to one point of B: Hausdorff 1, matching 4 (one of them must
  // go to the diagonal).
  const SizeFunction a = points({{0, 8, 1}, {1, 9, 1}});
  const SizeFunction b = points({{0.5, 8.5, 1}});
  CHECK(sfx::hausdorff_distance(a, b) == 0.5);
  CHECK(sfx::matching_distance(a, b) == 4);
}

TEST_CASE("Hausdorff distance equals its definition with the paper's pseudo-metric", "[persistence][hausdorff]") {
  // d(p, q) = min(‖p − q‖∞, max((y − x)/2, (y' − x')/2)) between cornerpoints, (y − x)/2 to the
  // diagonal; sets (multiplicities ignored) augmented with the diagonal.
  std::mt19937_64 rng(23);
  for (int trial = 0; trial < 2000; ++trial) {
    const auto pair = sfx::testing::random_pair(rng, trial, 12);
    if (!pair.a.cornerlines.empty() || !pair.b.cornerlines.empty()) continue;
    auto directed = [](const SizeFunction& from, const SizeFunction& to) {
      double worst = 0;
      for (const auto& p : from.cornerpoints) {
        if (p.multiplicity == 0) continue;
        const double hp = 0.5 * p.y - 0.5 * p.x;
        double best = hp;
        for (const auto& q : to.cornerpoints) {
          if (q.multiplicity == 0) continue;
          const double hq = 0.5 * q.y - 0.5 * q.x;
          const double move = std::max(std::fabs(p.x - q.x), std::fabs(p.y - q.y));
          best = std::min(best, std::min(move, std::max(hp, hq)));
        }
        worst = std::max(worst, best);
      }
      return worst;
    };
    INFO("trial " << trial << " (" << pair.kind << ")");
    REQUIRE(sfx::hausdorff_distance(pair.a, pair.b) == std::max(directed(pair.a, pair.b), directed(pair.b, pair.a)));
  }
}

TEST_CASE("Wasserstein distance: hand-computed examples", "[persistence][wasserstein]") {
  const SizeFunction a = points({{0, 2, 2}});
  const SizeFunction b = points({{0, 2.5, 1}});
  // One copy ↔ (0,2.5) at 0.5, the other to the diagonal at 1: W1 = 1.5, W2 = √1.25.
  CHECK(w(a, b, 1) == 1.5);
  CHECK(w(a, b, 2) == Approx(std::sqrt(1.25)).epsilon(1e-15));
  // L2 ground metric: the pair costs 0.5, the diagonal (y − x)/2·√2 = √2.
  CHECK(w(a, b, 1, 2) == Approx(0.5 + std::sqrt(2.0)).epsilon(1e-15));
  // L1: diagonal (y − x)/2·2 = y − x.
  CHECK(w(a, b, 1, 1) == Approx(0.5 + 2).epsilon(1e-15));
  // Only diagonals.
  CHECK(w(points({{0, 2, 1}, {0, 4, 1}}), SizeFunction{}, 1) == 3);
  CHECK(w(points({{0, 2, 1}, {0, 4, 1}}), SizeFunction{}, 2) == Approx(std::sqrt(5.0)).epsilon(1e-15));
  CHECK(w(SizeFunction{}, SizeFunction{}, 3) == 0);
}

TEST_CASE("Wasserstein distance: large p and q neither underflow nor overflow", "[persistence][wasserstein]") {
  // Costs of 1e-4 to the power 100 are 1e-400, below the smallest double: computed naively the
  // distance would be 0. In units of the matching distance it is exact.
  const SizeFunction a = points({{0, 2e-3, 1}});
  const SizeFunction b = points({{0, 2.1e-3, 1}});
  CHECK(w(a, b, 100) == Approx(1e-4).epsilon(1e-12));
  CHECK(w(a, b, 60) == Approx(1e-4).epsilon(1e-12));
  // L_1000 ground norm: |(0.01, 0.02)|_1000 = 0.02 (1 + 2^-1000)^(1/1000) = 0.02 to rounding.
  const SizeFunction c = points({{0, 2, 1}});
  const SizeFunction d = points({{0.01, 2.02, 1}});
  CHECK(w(c, d, 1, 1000) == Approx(0.02).epsilon(1e-12));
  CHECK(w(c, d, 1, 1000) >= sfx::matching_distance(c, d));
  // Far points and p = 100: the diagonal costs (1e4)^100 would overflow a naive sum of powers.
  const SizeFunction far_a = points({{0, 2e4, 1}, {0, 1e-3, 1}});
  const SizeFunction far_b = points({{0, 2e4 + 0.5, 1}});
  CHECK(w(far_a, far_b, 100) == Approx(std::pow(std::pow(0.5, 100) + std::pow(5e-4, 100), 0.01)).epsilon(1e-12));

  // Over random pairs: W_p falls with p towards the matching distance m, and
  // m <= W_p <= N^(1/p) m with N the cornerpoints and cornerlines counted with multiplicity.
  std::mt19937_64 rng(23);
  for (int trial = 0; trial < 400; ++trial) {
    const auto pair = sfx::testing::random_pair(rng, trial, 12);
    const double m = sfx::matching_distance(pair.a, pair.b);
    if (std::isinf(m)) continue;
    double units = 0;
    for (const auto* sf : {&pair.a, &pair.b}) {
      for (const auto& cp : sf->cornerpoints) units += cp.multiplicity;
      for (const auto& l : sf->cornerlines) units += l.multiplicity;
    }
    double previous = inf;
    for (double p : {1.0, 2.0, 5.0, 20.0, 100.0}) {
      INFO("trial " << trial << " (" << pair.kind << ") p " << p);
      const double wp = w(pair.a, pair.b, p);
      REQUIRE(wp <= previous * (1 + 1e-12) + 1e-300);
      REQUIRE(wp >= m * (1 - 1e-12));
      REQUIRE(wp <= std::pow(std::max(units, 1.0), 1 / p) * m * (1 + 1e-12));
      previous = wp;
    }
  }
}

TEST_CASE("Wasserstein (exact path) equals brute force on tiny diagrams", "[persistence][wasserstein]") {
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 1500; ++trial) {
    SizeFunction a = sfx::testing::random_diagram(rng, rng() % 4, 1, trial % 2 == 0, trial % 3 == 0, true, 0);
    SizeFunction b = sfx::testing::random_diagram(rng, rng() % 4, 1, trial % 2 == 0, false, true, 0);
    if (sfx::testing::to_pairs(a).size() + sfx::testing::to_pairs(b).size() > 8) continue;
    for (double p : {1.0, 2.0, 3.5}) {
      INFO("trial " << trial << " p " << p);
      const double expected = brute_force_wasserstein(a, b, p);
      REQUIRE(w(a, b, p) == Approx(expected).epsilon(1e-12).margin(1e-15));
    }
  }
}

TEST_CASE("distances: metric properties on random pairs", "[persistence][properties]") {
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < 3000; ++trial) {
    const auto pair = sfx::testing::random_pair(rng, trial, 15);
    const SizeFunction& a = pair.a;
    const SizeFunction& b = pair.b;
    INFO("trial " << trial << " (" << pair.kind << ")");
    const double m = sfx::matching_distance(a, b);
    const double h = sfx::hausdorff_distance(a, b);
    const double w1 = w(a, b, 1), w2 = w(a, b, 2);
    REQUIRE(h <= m);
    REQUIRE(h == sfx::hausdorff_distance(b, a));
    REQUIRE(m == sfx::matching_distance(b, a));
    REQUIRE(w1 == Approx(w(b, a, 1)).epsilon(1e-12));
    // W_p is non-increasing in p and bounded below by the bottleneck (p = ∞).
    const double slack = 1e-12 * pair.scale;
    REQUIRE(w1 >= w2 - slack);
    REQUIRE(w2 >= m - slack);
    REQUIRE(sfx::matching_distance(a, a) == 0);
    REQUIRE(sfx::hausdorff_distance(a, a) == 0);
    REQUIRE(w(a, a, 1) == 0);

    // Triangle inequality through a third diagram with the same cornerlines as a.
    SizeFunction c = sfx::testing::random_diagram(rng, rng() % 15, pair.scale, false, false, true, 0);
    c.cornerlines = a.cornerlines;
    const double ac = sfx::matching_distance(a, c), cb = sfx::matching_distance(c, b);
    REQUIRE(m <= ac + cb + slack);
    REQUIRE(w1 <= w(a, c, 1) + w(c, b, 1) + slack);
    REQUIRE(h <= sfx::hausdorff_distance(a, c) + sfx::hausdorff_distance(c, b) + slack);
  }
}

TEST_CASE("distances: translation and scaling equivariance", "[persistence][properties]") {
  std::mt19937_64 rng(41);
  for (int trial = 0; trial < 500; ++trial) {
    const auto pair = sfx::testing::random_pair(rng, trial, 20);
    auto map = [](SizeFunction sf) {  // exact in binary floating point: ×4, +8
      for (auto& p : sf.cornerpoints) p.x = 4 * p.x + 8, p.y = 4 * p.y + 8;
      for (auto& l : sf.cornerlines) l.x = 4 * l.x + 8;
      return sf;
    };
    if (pair.scale != 1) continue;  // keep the affine map exact
    const double m = sfx::matching_distance(pair.a, pair.b);
    const double mm = sfx::matching_distance(map(pair.a), map(pair.b));
    INFO("trial " << trial << " (" << pair.kind << ")");
    REQUIRE(mm == Approx(4 * m).epsilon(1e-14).margin(1e-13));
    REQUIRE(sfx::hausdorff_distance(map(pair.a), map(pair.b)) ==
            Approx(4 * sfx::hausdorff_distance(pair.a, pair.b)).epsilon(1e-14).margin(1e-13));
  }
}

TEST_CASE("distances reject invalid size functions and parameters", "[persistence][errors]") {
  const SizeFunction bad_order = points({{2, 1, 1}});
  const SizeFunction nan_point = points({{0, std::nan(""), 1}});
  const SizeFunction inf_point = points({{0, inf, 1}});
  const SizeFunction inf_line = points({}, {{inf, 1}});
  for (const auto* bad : {&bad_order, &nan_point, &inf_point, &inf_line}) {
    CHECK_THROWS_AS(sfx::matching_distance(*bad, SizeFunction{}), sfx::Error);
    CHECK_THROWS_AS(sfx::matching_distance(SizeFunction{}, *bad), sfx::Error);
    CHECK_THROWS_AS(sfx::hausdorff_distance(*bad, SizeFunction{}), sfx::Error);
    CHECK_THROWS_AS(w(*bad, SizeFunction{}, 1), sfx::Error);
  }
  CHECK_THROWS_WITH(sfx::matching_distance(SizeFunction{}, bad_order),
                    Contains("second size function") && Contains("cornerpoint 0 is (2, 1)"));
  CHECK_THROWS_WITH(sfx::matching_distance(inf_point, SizeFunction{}), Contains("first size function"));
  CHECK_THROWS_WITH(w(SizeFunction{}, SizeFunction{}, 0.5), Contains("1 <= p <= 100"));
  CHECK_THROWS_WITH(w(SizeFunction{}, SizeFunction{}, std::nan("")), Contains("1 <= p <= 100"));
  CHECK_THROWS_WITH(w(SizeFunction{}, SizeFunction{}, 101), Contains("1 <= p <= 100"));
  CHECK_THROWS_WITH(w(SizeFunction{}, SizeFunction{}, inf), Contains("matching distance"));
  CHECK_THROWS_WITH(w(SizeFunction{}, SizeFunction{}, 1, 0.5), Contains("internal_p"));
}
