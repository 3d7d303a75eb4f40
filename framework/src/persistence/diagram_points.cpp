#include "persistence/diagram_points.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <sfx/error.hpp>

namespace sfx::detail {

namespace {
std::string show(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

void collect_points(const SizeFunction& sf, const char* distance, const char* which, PointSet& out) {
  out.clear();
  const std::size_t n = sf.cornerpoints.size();
  out.x.reserve(n);
  out.y.reserve(n);
  out.half.reserve(n);
  out.mult.reserve(n);
  std::uint64_t units = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Cornerpoint& p = sf.cornerpoints[i];
    // Written so that NaN fails too.
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && p.x <= p.y))
      throw Error(std::string(distance) + " (" + which + " size function): cornerpoint " + std::to_string(i) + " is (" +
                  show(p.x) + ", " + show(p.y) + "); cornerpoints need finite coordinates with x <= y");
    if (p.x == p.y || p.multiplicity == 0) continue;
    out.x.push_back(p.x);
    out.y.push_back(p.y);
    // Halves first: y − x may overflow where y/2 − x/2 does not.
    out.half.push_back(0.5 * p.y - 0.5 * p.x);
    out.mult.push_back(p.multiplicity);
    units += p.multiplicity;
  }
  if (units > kMaxDistanceUnits)
    throw Error(std::string(distance) + " (" + which + " size function): " + std::to_string(units) +
                " cornerpoints counted with multiplicity, more than the " + std::to_string(kMaxDistanceUnits) +
                " the distances place one by one (a size graph has fewer cornerpoints than nodes); "
                "is this size function from a real size graph?");
}

void check_lines(const SizeFunction& sf, const char* distance, const char* which) {
  for (std::size_t i = 0; i < sf.cornerlines.size(); ++i)
    if (!std::isfinite(sf.cornerlines[i].x))
      throw Error(std::string(distance) + " (" + which + " size function): cornerline " + std::to_string(i) +
                  " is at x = " + show(sf.cornerlines[i].x) + "; cornerlines need a finite abscissa");
}

void sorted_lines(const SizeFunction& sf, std::vector<Cornerline>& out) {
  out.clear();
  for (const auto& l : sf.cornerlines)
    if (l.multiplicity > 0) out.push_back(l);
  auto less = [](const Cornerline& a, const Cornerline& b) { return a.x < b.x; };
  if (!std::is_sorted(out.begin(), out.end(), less)) std::sort(out.begin(), out.end(), less);
}

double line_matching_cost(const std::vector<Cornerline>& a, const std::vector<Cornerline>& b, double power) {
  std::uint64_t na = 0, nb = 0;
  for (const auto& l : a) na += l.multiplicity;
  for (const auto& l : b) nb += l.multiplicity;
  if (na != nb) return std::numeric_limits<double>::infinity();
  double result = 0;
  std::size_t i = 0, j = 0;
  std::uint64_t left_a = a.empty() ? 0 : a[0].multiplicity, left_b = b.empty() ? 0 : b[0].multiplicity;
  while (i < a.size() && j < b.size()) {
    // The next `run` units of both sequences pair a[i] with b[j].
    const std::uint64_t run = std::min(left_a, left_b);
    const double d = std::fabs(a[i].x - b[j].x);
    if (power < 0)
      result = std::max(result, d);
    else if (d > 0)
      result += static_cast<double>(run) * (power == 1 ? d : (power == 2 ? d * d : std::pow(d, power)));
    left_a -= run;
    left_b -= run;
    if (left_a == 0 && ++i < a.size()) left_a = a[i].multiplicity;
    if (left_b == 0 && ++j < b.size()) left_b = b[j].multiplicity;
  }
  return result;
}

void load_pair(const SizeFunction& first, const SizeFunction& second, const char* distance, DiagramPair& out) {
  collect_points(first, distance, "first", out.a);
  collect_points(second, distance, "second", out.b);
  check_lines(first, distance, "first");
  check_lines(second, distance, "second");
  sorted_lines(first, out.la);
  sorted_lines(second, out.lb);
}

}  // namespace sfx::detail
