// Random pairs of size functions covering the cases distances get wrong: empty sides, single
// points, multiplicities, points on the diagonal, identical diagrams, huge and tiny magnitudes,
// ties (coarse grids), and cornerlines.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include <sfx/size_function.hpp>

namespace sfx::testing {

struct DiagramPair {
  SizeFunction a, b;
  double scale = 1;  // typical magnitude of the coordinates
  const char* kind = "";
};

inline SizeFunction random_diagram(std::mt19937_64& rng, std::size_t points, double scale, bool grid, bool diagonal,
                                   bool repeats, std::size_t lines) {
  SizeFunction sf;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto coord = [&] {
    if (grid) return scale * static_cast<double>(rng() % 9) / 8.0;
    return scale * unit(rng);
  };
  for (std::size_t k = 0; k < points; ++k) {
    double x = coord(), y = coord();
    if (x > y) std::swap(x, y);
    if (diagonal && rng() % 5 == 0) y = x;
    std::uint32_t mult = 1;
    if (repeats && rng() % 3 == 0) mult = 1 + static_cast<std::uint32_t>(rng() % 3);
    sf.cornerpoints.push_back({x, y, mult});
  }
  for (std::size_t k = 0; k < lines; ++k) sf.cornerlines.push_back({coord(), rng() % 4 == 0 ? 2u : 1u});
  return sf;
}

// Kinds cycle with `index` so that every kind is hit often.
inline DiagramPair random_pair(std::mt19937_64& rng, int index, std::size_t max_points = 30) {
  DiagramPair p;
  const int kind = index % 10;
  auto size = [&] { return static_cast<std::size_t>(rng() % (max_points + 1)); };
  switch (kind) {
    case 0:
      p.kind = "empty side";
      p.a = random_diagram(rng, size(), 1, false, false, false, 0);
      break;
    case 1:
      p.kind = "one point each";
      p.a = random_diagram(rng, 1, 1, false, false, false, 0);
      p.b = random_diagram(rng, 1, 1, false, false, false, 0);
      break;
    case 2:
      p.kind = "multiplicities";
      p.a = random_diagram(rng, size(), 1, true, false, true, 0);
      p.b = random_diagram(rng, size(), 1, true, false, true, 0);
      break;
    case 3:
      p.kind = "points on the diagonal";
      p.a = random_diagram(rng, size(), 1, false, true, false, 0);
      p.b = random_diagram(rng, size(), 1, false, true, false, 0);
      break;
    case 4:
      p.kind = "identical";
      p.a = random_diagram(rng, size(), 1, rng() % 2 == 0, true, true, rng() % 3);
      p.b = p.a;
      std::shuffle(p.b.cornerpoints.begin(), p.b.cornerpoints.end(), rng);
      break;
    case 5:
      p.kind = "large magnitudes";
      p.scale = 1e9;
      p.a = random_diagram(rng, size(), p.scale, false, false, false, 0);
      p.b = random_diagram(rng, size(), p.scale, false, false, false, 0);
      for (auto* sf : {&p.a, &p.b})
        for (auto& q : sf->cornerpoints) q.x += 3e9, q.y += 3e9;
      p.scale = 4e9;
      break;
    case 6:
      p.kind = "small magnitudes";
      p.scale = 1e-7;
      p.a = random_diagram(rng, size(), p.scale, false, false, false, 0);
      p.b = random_diagram(rng, size(), p.scale, false, false, false, 0);
      break;
    case 7:
      p.kind = "ties on a grid";
      p.a = random_diagram(rng, size(), 1, true, true, false, 0);
      p.b = random_diagram(rng, size(), 1, true, true, false, 0);
      break;
    case 8: {
      p.kind = "cornerlines, same count";
      const std::size_t lines = 1 + rng() % 3;
      p.a = random_diagram(rng, size(), 1, false, false, false, lines);
      p.b = random_diagram(rng, size(), 1, false, false, false, 0);
      std::uniform_real_distribution<double> unit(0, 1);
      for (const auto& l : p.a.cornerlines) p.b.cornerlines.push_back({unit(rng), l.multiplicity});
      break;
    }
    default:
      p.kind = "general";
      p.a = random_diagram(rng, size(), 1, false, false, rng() % 2 == 0, 0);
      p.b = random_diagram(rng, size(), 1, false, false, rng() % 2 == 0, 0);
      if (rng() % 4 == 0) {  // different numbers of cornerlines: +inf
        p.a.cornerlines.push_back({0.5, 1});
      }
      break;
  }
  if (rng() % 2) std::swap(p.a, p.b);
  return p;
}

// (birth, death) pairs with multiplicities expanded and cornerlines as (x, +inf).
inline std::vector<std::pair<double, double>> to_pairs(const SizeFunction& sf) {
  std::vector<std::pair<double, double>> out;
  for (const auto& p : sf.cornerpoints)
    for (std::uint32_t k = 0; k < p.multiplicity; ++k) out.emplace_back(p.x, p.y);
  for (const auto& l : sf.cornerlines)
    for (std::uint32_t k = 0; k < l.multiplicity; ++k) out.emplace_back(l.x, std::numeric_limits<double>::infinity());
  return out;
}

}  // namespace sfx::testing
