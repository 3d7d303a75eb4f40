// The only translation unit that includes Hera (header-only, heavy templates): keep it alone.
#include "persistence/auction.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include <hera/wasserstein/wasserstein.h>

#include <sfx/error.hpp>

namespace sfx::detail {

double auction_wasserstein_cost(const PointSet& a, const PointSet& b, double p, double internal_p,
                                double relative_error) {
  std::vector<std::pair<double, double>> da, db;
  auto expand = [](const PointSet& s, std::vector<std::pair<double, double>>& out) {
    for (std::size_t i = 0; i < s.size(); ++i)
      for (std::uint32_t k = 0; k < s.mult[i]; ++k) out.emplace_back(s.x[i], s.y[i]);
  };
  expand(a, da);
  expand(b, db);
  hera::AuctionParams<double> params;
  params.wasserstein_power = p;
  params.internal_p = std::isinf(internal_p) ? hera::get_infinity<double>() : internal_p;
  params.delta = relative_error;
  try {
    return hera::wasserstein_cost(da, db, params);
  } catch (const std::exception& e) {
    throw Error(std::string("wasserstein_distance: the auction algorithm failed: ") + e.what());
  }
}

}  // namespace sfx::detail
