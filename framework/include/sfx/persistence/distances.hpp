// Distances between size functions (paper §5) and distance matrices.
//
// Common conventions. A size function is a multiset of cornerpoints p = (x, y), x < y, and of
// cornerlines x = a (points (a, +inf)). The ground cost between two cornerpoints is the max-norm
// ‖p − p'‖∞ = max(|x − x'|, |y − y'|); a cornerpoint may instead be moved onto the diagonal
// {x = y} at cost (y − x)/2 (its max-norm distance to the diagonal). This is the paper's
// pseudo-metric d(p, p') = min(‖p − p'‖∞, max((y − x)/2, (y' − x')/2)) once both sides are
// augmented with the diagonal. Cornerlines can only be matched to cornerlines, at cost |a − a'|
// (they cannot go to the diagonal, nor to a cornerpoint: both are at infinite distance).
// Cornerpoints on the diagonal (x == y) and entries of multiplicity 0 count for nothing.
// All functions validate their input (finite coordinates, x <= y) and throw sfx::Error.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

#include <sfx/size_function.hpp>

namespace sfx {

// The matching distance (paper §5): min over bijections σ between the two formal series, each
// augmented with the diagonal, of max_i d(a_i, b_σ(i)) — the bottleneck distance with the
// max-norm ground metric. Cornerlines are matched in sorted order (optimal on a line); if the
// two size functions have a different number of cornerlines (counted with multiplicity, i.e.
// size graphs with a different number of connected components) the distance is +inf.
// Exact: the result is one of the candidate costs, found by binary search over the pruned,
// sorted candidates with a bipartite covering test in which repeated points are capacities.
// It equals hera::bottleneckDistExact and Gudhi::persistence_diagram::bottleneck_distance(a, b, 0)
// up to the rounding of the diagonal cost (a few ulps of the largest coordinate); GUDHI 3.7's
// exact mode occasionally overestimates (an early exit in its augmenting-path search,
// GUDHI/gudhi-devel PR #1367), which the differential tests check and count.
// Thread-safe (per-thread scratch buffers); no allocation once the buffers have grown.
double matching_distance(const SizeFunction& a, const SizeFunction& b);

// The Hausdorff distance between the two formal series seen as sets (multiplicities ignored),
// each augmented with the diagonal Δ, under the same ground costs:
//   d_H(A, B) = max( max_{p ∈ A} min_{q ∈ B ∪ Δ} c(p, q),  max_{q ∈ B} min_{p ∈ A ∪ Δ} c(p, q) )
// with c(point, point) = ‖p − q‖∞, c(point, Δ) = (y − x)/2, c(line a, line a') = |a − a'| and
// c = +inf between a line and a point or Δ. Hence it is +inf iff exactly one side has
// cornerlines. Always d_H <= matching_distance; symmetric; 0 on identical inputs.
double hausdorff_distance(const SizeFunction& a, const SizeFunction& b);

struct WassersteinOptions {
  // Ground metric L_q between cornerpoints (q = internal_p >= 1); +inf is the max-norm of the
  // matching distance. The cost of the diagonal is the L_q distance to the nearest point of it:
  // ((y − x)/2)·2^(1/q).
  double internal_p = std::numeric_limits<double>::infinity();
  // Exact (a min-cost flow on the augmented diagrams, see wasserstein_distance.cpp) when the two
  // diagrams have at most this many cornerpoints together (counted with multiplicity); larger
  // ones use Hera's auction (hera::wasserstein_cost) with relative error
  // `auction_relative_error`.
  std::size_t exact_limit = 400;
  double auction_relative_error = 1e-9;
};

// The largest p wasserstein_distance accepts: W_p is within a factor N^(1/p) of the matching
// distance (N cornerpoints), so larger p add nothing but rounding.
constexpr double kMaxWassersteinP = 100;

// The p-Wasserstein distance (1 <= p <= kMaxWassersteinP): ( min_σ Σ_i c(a_i, b_σ(i))^p )^(1/p)
// over the same augmented formal series and ground costs; cornerlines are matched in sorted order
// (optimal for a convex cost on a line) and a different number of them gives +inf. Costs are
// computed in units of the largest diagonal or cornerline cost (of the matching distance when
// that would underflow; the auction always uses it), so large p and q neither underflow nor
// overflow.
// Throws sfx::Error if p is outside [1, kMaxWassersteinP], or internal_p < 1.
double wasserstein_distance(const SizeFunction& a, const SizeFunction& b, double p,
                            const WassersteinOptions& options = {});

// An n × n symmetric matrix of distances between n size functions (models), row-major.
struct DistanceMatrix {
  std::size_t count = 0;       // number of models n
  std::vector<double> values;  // n*n entries, values[i*n + j] = d(model i, model j)

  double operator()(std::size_t i, std::size_t j) const { return values[i * count + j]; }
  // Bounds-checked access; throws sfx::Error naming the index.
  double at(std::size_t i, std::size_t j) const;
};

using SizeFunctionDistance = std::function<double(const SizeFunction&, const SizeFunction&)>;

// All pairwise distances. Only the upper triangle is evaluated (d(i, j) for i < j), mirrored to
// the lower one; the diagonal is 0. Parallel with oneTBB on `threads` threads (0 = all
// available); each entry is computed independently, so the result does not depend on the
// thread count. `distance` must be thread-safe. An exception thrown by it is rethrown here.
DistanceMatrix distance_matrix(const std::vector<SizeFunction>& functions, const SizeFunctionDistance& distance,
                               int threads = 0);

}  // namespace sfx
