// Internal helpers shared by the distance implementations: flat point arrays, input checks and
// the cornerline part of the distances.
#pragma once

#include <cstdint>
#include <vector>

#include <sfx/size_function.hpp>

namespace sfx::detail {

// The cornerpoints that count (x < y, multiplicity > 0) as flat arrays; half = (y − x)/2 is the
// max-norm cost of sending the point to the diagonal.
struct PointSet {
  std::vector<double> x, y, half;
  std::vector<std::uint32_t> mult;

  std::size_t size() const { return x.size(); }
  void clear() {
    x.clear();
    y.clear();
    half.clear();
    mult.clear();
  }
};

// The most cornerpoints, counted with multiplicity, one size function may have in a distance: the
// exact algorithms place them one unit at a time (time and memory grow with the multiplicity).
constexpr std::uint64_t kMaxDistanceUnits = std::uint64_t{1} << 24;

// Validates `sf` (throws sfx::Error naming the distance and which argument: "first"/"second";
// the message is built only on error, this runs once per pair) and fills `out`.
void collect_points(const SizeFunction& sf, const char* distance, const char* which, PointSet& out);

// Validates the cornerlines of `sf` (finite x).
void check_lines(const SizeFunction& sf, const char* distance, const char* which);

// Cornerlines as a sorted sequence of (x, multiplicity) without zero multiplicities.
void sorted_lines(const SizeFunction& sf, std::vector<Cornerline>& out);

// Matching of two sorted cornerline sequences in order: max |a_i − b_i| (power < 0) or
// Σ |a_i − b_i|^power. +inf if the counts (with multiplicity) differ.
double line_matching_cost(const std::vector<Cornerline>& a, const std::vector<Cornerline>& b, double power);

// Both size functions of a distance, validated and flattened: points and sorted cornerlines.
struct DiagramPair {
  PointSet a, b;
  std::vector<Cornerline> la, lb;
};

// Fills `out` from (first, second); errors name `distance` and which argument is wrong.
void load_pair(const SizeFunction& first, const SizeFunction& second, const char* distance, DiagramPair& out);

}  // namespace sfx::detail
