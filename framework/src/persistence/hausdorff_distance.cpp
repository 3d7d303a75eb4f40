#include <sfx/persistence/distances.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "persistence/diagram_points.hpp"

namespace sfx {

namespace {

struct Scratch : detail::DiagramPair {
  std::vector<double> colmin;
};

// max over lines of `from` of the distance to the nearest line of `to` (both sorted, non-empty).
double directed_lines(const std::vector<Cornerline>& from, const std::vector<Cornerline>& to) {
  double result = 0;
  std::size_t j = 0;
  for (const auto& l : from) {
    while (j + 1 < to.size() && to[j + 1].x <= l.x) ++j;
    double best = std::fabs(l.x - to[j].x);
    if (j + 1 < to.size()) best = std::min(best, std::fabs(to[j + 1].x - l.x));
    result = std::max(result, best);
  }
  return result;
}

// Not inlined, so that callers keep a plain reference (see size_function.cpp).
[[gnu::noinline]] Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

double hausdorff_distance(const SizeFunction& a, const SizeFunction& b) {
  Scratch& s = scratch();
  detail::load_pair(a, b, "hausdorff_distance", s);

  double result = 0;
  if (s.la.empty() != s.lb.empty()) return std::numeric_limits<double>::infinity();
  if (!s.la.empty()) result = std::max(directed_lines(s.la, s.lb), directed_lines(s.lb, s.la));

  // Each point's nearest partner among the other side's points and the diagonal.
  const auto& A = s.a;
  const auto& B = s.b;
  s.colmin.assign(B.half.begin(), B.half.end());
  for (std::size_t i = 0; i < A.size(); ++i) {
    double best = A.half[i];
    for (std::size_t j = 0; j < B.size(); ++j) {
      const double dij = std::max(std::fabs(A.x[i] - B.x[j]), std::fabs(A.y[i] - B.y[j]));
      best = std::min(best, dij);
      s.colmin[j] = std::min(s.colmin[j], dij);
    }
    result = std::max(result, best);
  }
  for (double c : s.colmin) result = std::max(result, c);
  return result;
}

}  // namespace sfx
