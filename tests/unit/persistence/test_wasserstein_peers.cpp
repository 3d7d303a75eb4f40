// Differential test of the Wasserstein distance (exact Hungarian, and the auction path for
// large diagrams) against Hera's auction run with a tight relative error.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <hera/wasserstein/wasserstein.h>

#include <sfx/persistence/distances.hpp>

#include "unit/persistence/random_diagrams.hpp"

namespace {

double hera_wasserstein(const sfx::SizeFunction& a, const sfx::SizeFunction& b, double p, double q, double delta) {
  hera::AuctionParams<double> params;
  params.wasserstein_power = p;
  params.internal_p = std::isinf(q) ? hera::get_infinity<double>() : q;
  params.delta = delta;
  // Hera 1.0's auction hangs or crashes when one diagram has off-diagonal finite points and the
  // other has none but is not empty (only points at infinity or on the diagonal): give it the
  // off-diagonal points and the cornerlines separately.
  auto split = [](const sfx::SizeFunction& sf, bool lines) {
    std::vector<std::pair<double, double>> out;
    for (const auto& pt : sfx::testing::to_pairs(sf))
      if (std::isinf(pt.second) == lines && pt.first != pt.second) out.push_back(pt);
    return out;
  };
  const double lines = hera::wasserstein_cost(split(a, true), split(b, true), params);
  const double finite = hera::wasserstein_cost(split(a, false), split(b, false), params);
  return std::pow(lines + finite, 1 / p);
}

}  // namespace

TEST_CASE("Wasserstein distance equals Hera's auction (relative error 1e-10) on 10000 pairs",
          "[persistence][wasserstein][peers]") {
  std::mt19937_64 rng(51);
  const double inf = std::numeric_limits<double>::infinity();
  const double ps[] = {1.0, 2.0, 3.0};
  const double qs[] = {inf, 1.0, 2.0};
  int infinite = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    const auto pair = sfx::testing::random_pair(rng, trial, 12);
    const double p = ps[trial % 3], q = qs[(trial / 3) % 3];
    sfx::WassersteinOptions options;
    options.internal_p = q;
    const double ours = sfx::wasserstein_distance(pair.a, pair.b, p, options);
    const double peer = hera_wasserstein(pair.a, pair.b, p, q, 1e-10);
    INFO("trial " << trial << " (" << pair.kind << ") p=" << p << " q=" << q << ": sfx " << ours << ", Hera " << peer);
    if (std::isinf(peer)) {
      REQUIRE(std::isinf(ours));
      ++infinite;
      continue;
    }
    // Hera guarantees a relative error of the cost (the p-th power) of at most delta.
    REQUIRE(std::fabs(ours - peer) <= 1e-10 * ours + 1e-13 * pair.scale);
    if (std::string(pair.kind) == "identical") REQUIRE(ours == 0);
  }
  CHECK(infinite > 100);
}

TEST_CASE("Wasserstein distance: auction path agrees with the exact path on large diagrams",
          "[persistence][wasserstein]") {
  std::mt19937_64 rng(52);
  for (int trial = 0; trial < 6; ++trial) {
    const auto a = sfx::testing::random_diagram(rng, 150 + 20 * trial, 1, trial % 2 == 0, false, true, 1);
    const auto b = sfx::testing::random_diagram(rng, 140 + 25 * trial, 1, false, false, true, 1);
    const double p = 1 + trial % 2;
    sfx::WassersteinOptions exact, auction;
    exact.exact_limit = 100000;
    auction.exact_limit = 0;
    const double e = sfx::wasserstein_distance(a, b, p, exact);
    const double x = sfx::wasserstein_distance(a, b, p, auction);
    INFO("trial " << trial << " exact " << e << " auction " << x);
    // The auction's relative error bounds the cost, i.e. the p-th power of the distance.
    REQUIRE(x >= e * (1 - 1e-12));
    REQUIRE(std::pow(x, p) <= std::pow(e, p) * (1 + 2e-9));
  }
}
