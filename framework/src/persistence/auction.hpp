// Internal: Hera's auction algorithm for the finite part of large Wasserstein problems.
#pragma once

#include "persistence/diagram_points.hpp"

namespace sfx::detail {

// Σ c(a, σ(a))^p of an optimal matching of the cornerpoints, within relative error
// `relative_error` (Hera's guarantee). internal_p = +inf is the max-norm.
double auction_wasserstein_cost(const PointSet& a, const PointSet& b, double p, double internal_p,
                                double relative_error);

}  // namespace sfx::detail
