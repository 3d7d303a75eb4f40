// p-Wasserstein distance: exact Hungarian algorithm on the augmented cost matrix for small
// diagrams, Hera's auction for large ones.
#include <sfx/distances.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <sfx/error.hpp>

#include "persistence/auction.hpp"
#include "persistence/diagram_points.hpp"

namespace sfx {

namespace {

struct Scratch : detail::DiagramPair {
  std::vector<double> ax, ay, adiag, bx, by, bdiag, cost, u, v, minv;
  std::vector<int> match, way;
  std::vector<char> used;
};

// L_q norm of (dx, dy), factored by the larger component so that large q cannot underflow
// ((1e-2)^1000 is 0 in double) or overflow.
double ground(double dx, double dy, double q) {
  dx = std::fabs(dx);
  dy = std::fabs(dy);
  if (std::isinf(q)) return std::max(dx, dy);
  if (q == 1) return dx + dy;
  if (q == 2) return std::hypot(dx, dy);
  const double big = std::max(dx, dy), small = std::min(dx, dy);
  if (!(big > 0)) return 0;
  return big * std::pow(1 + std::pow(small / big, q), 1 / q);
}

double power(double d, double p) { return p == 1 ? d : (p == 2 ? d * d : std::pow(d, p)); }

// Units (points expanded by multiplicity) with their diagonal cost^p, at most `cap`.
void expand(const detail::PointSet& s, double p, double diag_factor, double cap, std::vector<double>& x,
            std::vector<double>& y, std::vector<double>& diag) {
  x.clear();
  y.clear();
  diag.clear();
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::uint32_t k = 0; k < s.mult[i]; ++k) {
      x.push_back(s.x[i]);
      y.push_back(s.y[i]);
      diag.push_back(std::min(power(s.half[i] * diag_factor, p), cap));
    }
}

// Minimum-cost perfect assignment on the square (n+m) × (n+m) matrix
//   [ c(a_i, b_j)^p   diag(a_i)^p ]
//   [ diag(b_j)^p     0           ]
// (Hungarian algorithm with potentials, O(N^3)); returns the sum of the chosen costs. Costs are
// capped at `cap`, which the caller chooses above the optimum, so no optimal matching changes and
// every entry stays finite.
double hungarian(Scratch& s, double p, double q, double cap) {
  const std::size_t n = s.ax.size(), m = s.bx.size(), N = n + m;
  s.cost.resize(N * N);
  for (std::size_t i = 0; i < N; ++i) {
    double* row = s.cost.data() + i * N;
    for (std::size_t j = 0; j < N; ++j) {
      if (i < n && j < m)
        row[j] = std::min(power(ground(s.ax[i] - s.bx[j], s.ay[i] - s.by[j], q), p), cap);
      else if (i < n)
        row[j] = s.adiag[i];
      else if (j < m)
        row[j] = s.bdiag[j];
      else
        row[j] = 0;
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based potentials; match[j] = row assigned to column j (0 = none).
  s.u.assign(N + 1, 0);
  s.v.assign(N + 1, 0);
  s.match.assign(N + 1, 0);
  s.way.assign(N + 1, 0);
  for (std::size_t i = 1; i <= N; ++i) {
    s.match[0] = static_cast<int>(i);
    std::size_t j0 = 0;
    s.minv.assign(N + 1, inf);
    s.used.assign(N + 1, 0);
    do {
      s.used[j0] = 1;
      const std::size_t i0 = static_cast<std::size_t>(s.match[j0]);
      double delta = inf;
      std::size_t j1 = 0;
      const double* row = s.cost.data() + (i0 - 1) * N;
      for (std::size_t j = 1; j <= N; ++j) {
        if (s.used[j]) continue;
        const double cur = row[j - 1] - s.u[i0] - s.v[j];
        if (cur < s.minv[j]) {
          s.minv[j] = cur;
          s.way[j] = static_cast<int>(j0);
        }
        if (s.minv[j] < delta) {
          delta = s.minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= N; ++j) {
        if (s.used[j]) {
          s.u[static_cast<std::size_t>(s.match[j])] += delta;
          s.v[j] -= delta;
        } else {
          s.minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (s.match[j0] != 0);
    do {
      const std::size_t j1 = static_cast<std::size_t>(s.way[j0]);
      s.match[j0] = s.match[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  double total = 0;
  for (std::size_t j = 1; j <= N; ++j)
    total += s.cost[(static_cast<std::size_t>(s.match[j]) - 1) * N + (j - 1)];
  return total;
}

std::string show(double v) { return std::to_string(v); }

// Not inlined, so that callers keep a plain reference (see size_function.cpp).
[[gnu::noinline]] Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

double wasserstein_distance(const SizeFunction& a, const SizeFunction& b, double p,
                            const WassersteinOptions& options) {
  if (!(p >= 1) || !(p <= kMaxWassersteinP))
    throw Error("wasserstein_distance: p = " + show(p) + ", expected 1 <= p <= " + show(kMaxWassersteinP) +
                " (W_p approaches the matching distance, its p = inf limit, long before)");
  const double q = options.internal_p;
  if (!(q >= 1))
    throw Error("wasserstein_distance: internal_p = " + show(q) + ", expected q >= 1 or +inf (max-norm)");
  if (!(options.auction_relative_error > 0))
    throw Error("wasserstein_distance: auction_relative_error must be > 0");

  // Scale: the matching distance S. Every matching has a cost at least S under any L_q (q >= 1:
  // L_q costs are at least the max-norm ones), so in units of S the optimal sum of costs^p is at
  // least 1 and cannot underflow (costs below 1e-3 S vanish at p = 100, which is exact to
  // rounding); and the bottleneck-optimal matching bounds it by (units) * 2^(p/q).
  Scratch& s = scratch();
  detail::load_pair(a, b, "wasserstein_distance", s);  // validates both
  const double scale = matching_distance(a, b);       // +inf for unequal numbers of cornerlines
  if (std::isinf(scale)) return scale;
  if (!(scale > 0)) return 0;  // a perfect matching of zero costs under every L_q
  for (detail::PointSet* set : {&s.a, &s.b})
    for (std::size_t i = 0; i < set->size(); ++i) {
      set->x[i] /= scale;
      set->y[i] /= scale;
      set->half[i] /= scale;
    }
  for (auto* lines : {&s.la, &s.lb})
    for (Cornerline& l : *lines) l.x /= scale;
  const double lines = detail::line_matching_cost(s.la, s.lb, p);

  // The L_q distance from (x, y) to the diagonal is ((y − x)/2)·2^(1/q).
  const double diag_factor = std::isinf(q) ? 1.0 : std::pow(2.0, 1 / q);
  std::uint64_t units = 0;
  for (auto mlt : s.a.mult) units += mlt;
  for (auto mlt : s.b.mult) units += mlt;
  // Above the optimum (see above): a capped cost is never in an optimal matching.
  const double cap = 2.0 * static_cast<double>(units + 1) * std::pow(2.0, std::isinf(q) ? 0.0 : p / q);

  double finite = 0;
  if (s.a.size() == 0 || s.b.size() == 0) {
    for (const auto* set : {&s.a, &s.b})
      for (std::size_t i = 0; i < set->size(); ++i)
        finite += static_cast<double>(set->mult[i]) * power(set->half[i] * diag_factor, p);
  } else if (units <= options.exact_limit) {
    expand(s.a, p, diag_factor, cap, s.ax, s.ay, s.adiag);
    expand(s.b, p, diag_factor, cap, s.bx, s.by, s.bdiag);
    finite = hungarian(s, p, q, cap);
  } else {
    // Hera computes its own costs^p; they stay finite while the largest possible cost does.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto* set : {&s.a, &s.b})
      for (std::size_t i = 0; i < set->size(); ++i) {
        lo = std::min({lo, set->x[i], set->y[i]});
        hi = std::max({hi, set->x[i], set->y[i]});
      }
    if (!std::isfinite(power(2 * (hi - lo), p)))
      throw Error("wasserstein_distance: p = " + show(p) + " is too large for these " + std::to_string(units) +
                  " cornerpoints: the auction's costs^p would overflow; use a smaller p, a larger exact_limit, or "
                  "the matching distance");
    finite = detail::auction_wasserstein_cost(s.a, s.b, p, q, options.auction_relative_error);
  }
  return scale * std::pow(finite + lines, 1 / p);
}

}  // namespace sfx
