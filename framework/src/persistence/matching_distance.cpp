// Exact matching (bottleneck) distance for the small diagrams size graphs produce.
//
// The optimum is one of the candidate costs {(y−x)/2} ∪ {‖a − b‖∞}. For a threshold r, a
// matching of cost <= r exists iff every "heavy" point (one with (y−x)/2 > r, which cannot go to
// the diagonal) can be matched to a point of the other diagram within r. By the
// Mendelsohn–Dulmage theorem this holds iff the heavy points of A can be matched into B and,
// separately, the heavy points of B into A — two one-sided covering problems, each solved by
// augmenting paths: a repeated point is one point with a capacity (no copies in the distance
// table), but its units are placed one at a time, so time and memory grow with the total
// multiplicity (bounded by detail::kMaxDistanceUnits).
// Candidates are pruned to [lower, upper] bounds before the binary search:
//   lower = max over points p of min((y−x)/2, distance to the nearest point of the other side)
//   upper = max (y−x)/2 (everything to the diagonal),
// and a pair (a, b) is a candidate only if ‖a − b‖∞ < max of their diagonal costs (otherwise
// sending both to the diagonal is never worse).
#include <sfx/persistence/distances.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "persistence/diagram_points.hpp"

namespace sfx {

namespace {

// One-sided covering test: can every unit of every U point with half > r be assigned to a V
// point within distance r, V point j taking at most cap[j] units?
class Cover {
 public:
  void prepare(std::size_t nu, const std::vector<std::uint32_t>& cap) {
    nu_ = nu;
    nv_ = cap.size();
    offset_.assign(nv_ + 1, 0);
    for (std::size_t v = 0; v < nv_; ++v) offset_[v + 1] = offset_[v] + cap[v];
    owner_.resize(offset_[nv_]);
    load_.resize(nv_);
    seen_v_.assign(nv_, 0);
    from_v_.resize(nv_);
    seen_u_.assign(nu_, 0);
    via_slot_.resize(nu_);
    via_v_.resize(nu_);
    queue_.resize(nu_);
    stamp_ = 0;
  }

  // d: nu × nv row-major distances.
  bool run(const double* d, const std::vector<std::uint32_t>& demand, const std::vector<double>& half,
           const std::vector<std::uint32_t>& cap, double r) {
    std::fill(load_.begin(), load_.end(), 0u);
    for (std::uint32_t u = 0; u < nu_; ++u) {
      if (!(half[u] > r)) continue;
      const double* row = d + std::size_t(u) * nv_;
      for (std::uint32_t k = 0; k < demand[u]; ++k) {
        if (!place_greedy(u, row, cap, r) && !place_augmenting(u, d, cap, r)) return false;
      }
    }
    return true;
  }

 private:
  bool place_greedy(std::uint32_t u, const double* row, const std::vector<std::uint32_t>& cap, double r) {
    for (std::uint32_t v = 0; v < nv_; ++v)
      if (row[v] <= r && load_[v] < cap[v]) {
        owner_[offset_[v] + load_[v]++] = u;
        return true;
      }
    return false;
  }

  // Breadth-first search for an augmenting path u0 → v0 ~ u1 → v1 ~ ... → v_t with a free slot,
  // where v_i ~ u_{i+1} means u_{i+1} holds a slot of v_i and can move.
  bool place_augmenting(std::uint32_t u0, const double* d, const std::vector<std::uint32_t>& cap, double r) {
    if (++stamp_ == 0) {  // stamps wrapped: clear the marks
      std::fill(seen_u_.begin(), seen_u_.end(), 0u);
      std::fill(seen_v_.begin(), seen_v_.end(), 0u);
      stamp_ = 1;
    }
    std::size_t head = 0, tail = 0;
    queue_[tail++] = u0;
    seen_u_[u0] = stamp_;
    while (head < tail) {
      const std::uint32_t u = queue_[head++];
      const double* row = d + std::size_t(u) * nv_;
      for (std::uint32_t v = 0; v < nv_; ++v) {
        if (!(row[v] <= r) || seen_v_[v] == stamp_) continue;
        seen_v_[v] = stamp_;
        from_v_[v] = u;
        if (load_[v] < cap[v]) {
          augment(u0, v, offset_[v] + load_[v]++);
          return true;
        }
        for (std::uint32_t s = offset_[v]; s < offset_[v + 1]; ++s) {
          const std::uint32_t w = owner_[s];
          if (seen_u_[w] == stamp_) continue;
          seen_u_[w] = stamp_;
          via_slot_[w] = s;
          via_v_[w] = v;
          queue_[tail++] = w;
        }
      }
    }
    return false;
  }

  void augment(std::uint32_t u0, std::uint32_t v, std::uint32_t slot) {
    std::uint32_t u = from_v_[v];
    owner_[slot] = u;
    while (u != u0) {
      const std::uint32_t s = via_slot_[u], pv = via_v_[u];
      const std::uint32_t prev = from_v_[pv];
      owner_[s] = prev;  // u leaves slot s of pv (it took `slot` further along) for prev
      u = prev;
    }
  }

  std::uint32_t nu_ = 0, nv_ = 0;
  std::vector<std::uint32_t> offset_, owner_, load_;
  std::vector<std::uint32_t> seen_v_, from_v_, seen_u_, via_slot_, via_v_, queue_;
  std::uint32_t stamp_ = 0;
};

struct Scratch : detail::DiagramPair {
  std::vector<double> d, dt, candidates;
  Cover cover_a, cover_b;
};

// Not inlined, so that callers keep a plain reference (see size_function.cpp).
[[gnu::noinline]] Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

double finite_bottleneck(Scratch& s) {
  const detail::PointSet& A = s.a;
  const detail::PointSet& B = s.b;
  const std::size_t n = A.size(), m = B.size();
  double upper = 0;
  for (double h : A.half) upper = std::max(upper, h);
  for (double h : B.half) upper = std::max(upper, h);
  if (n == 0 || m == 0) return upper;

  s.d.resize(n * m);
  s.dt.resize(n * m);
  double lower = 0;
  // Column minima of the distance matrix, seeded with the diagonal costs of B.
  std::vector<double>& colmin = s.candidates;  // reused as scratch before candidates are built
  colmin.assign(B.half.begin(), B.half.end());
  for (std::size_t i = 0; i < n; ++i) {
    double best = A.half[i];
    double* row = s.d.data() + i * m;
    for (std::size_t j = 0; j < m; ++j) {
      const double dij = std::max(std::fabs(A.x[i] - B.x[j]), std::fabs(A.y[i] - B.y[j]));
      row[j] = dij;
      s.dt[j * n + i] = dij;
      best = std::min(best, dij);
      colmin[j] = std::min(colmin[j], dij);
    }
    lower = std::max(lower, best);
  }
  for (double c : colmin) lower = std::max(lower, c);
  if (lower >= upper) return upper;

  auto& cand = s.candidates;
  cand.clear();
  for (double h : A.half)
    if (h >= lower) cand.push_back(h);
  for (double h : B.half)
    if (h >= lower) cand.push_back(h);
  for (std::size_t i = 0; i < n; ++i) {
    const double* row = s.d.data() + i * m;
    for (std::size_t j = 0; j < m; ++j) {
      const double dij = row[j];
      if (dij >= lower && dij < upper && dij < std::max(A.half[i], B.half[j])) cand.push_back(dij);
    }
  }
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end()), cand.end());

  s.cover_a.prepare(n, B.mult);
  s.cover_b.prepare(m, A.mult);
  auto feasible = [&](double r) {
    return s.cover_a.run(s.d.data(), A.mult, A.half, B.mult, r) &&
           s.cover_b.run(s.dt.data(), B.mult, B.half, A.mult, r);
  };
  // cand.back() == upper is always feasible: find the first feasible candidate.
  std::size_t lo = 0, hi = cand.size() - 1;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (feasible(cand[mid]))
      hi = mid;
    else
      lo = mid + 1;
  }
  return cand[lo];
}

}  // namespace

double matching_distance(const SizeFunction& a, const SizeFunction& b) {
  Scratch& s = scratch();
  detail::load_pair(a, b, "matching_distance", s);
  const double lines = detail::line_matching_cost(s.la, s.lb, -1);
  if (lines == std::numeric_limits<double>::infinity()) return lines;
  return std::max(lines, finite_bottleneck(s));
}

}  // namespace sfx
