// Random size graphs and size functions for the persistence tests.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include <sfx/size_function.hpp>

namespace sfx::testing {

struct RandomSizeGraph {
  std::size_t n = 0;
  std::vector<std::array<std::uint32_t, 2>> edges;
  std::vector<double> phi;
};

// Mostly tree-like graphs (like skeletal graphs) with extra cycles, missing tree edges
// (disconnected graphs), repeated edges and self-loops; φ drawn with many ties (few distinct
// values), as dyadic rationals (exact under affine maps) or as arbitrary doubles.
inline RandomSizeGraph random_size_graph(std::mt19937_64& rng, std::size_t n, bool dyadic_only = false) {
  RandomSizeGraph g;
  g.n = n;
  auto uniform = [&](std::uint64_t k) { return k == 0 ? 0 : rng() % k; };
  const int mode = dyadic_only ? static_cast<int>(uniform(2)) : static_cast<int>(uniform(3));
  const std::uint64_t distinct = 2 + uniform(8);
  std::uniform_real_distribution<double> real(-10.0, 10.0);
  for (std::size_t v = 0; v < n; ++v) {
    if (mode == 0)
      g.phi.push_back(static_cast<double>(uniform(distinct)));
    else if (mode == 1)
      g.phi.push_back(static_cast<double>(uniform(1 << 16)) / 1024.0 - 32.0);
    else
      g.phi.push_back(real(rng));
  }
  if (n == 0) return g;
  const std::uint64_t drop_per_mille = uniform(4) == 0 ? 100 : 0;
  for (std::uint32_t v = 1; v < n; ++v)
    if (uniform(1000) >= drop_per_mille) g.edges.push_back({static_cast<std::uint32_t>(uniform(v)), v});
  const std::uint64_t extra = uniform(n / 4 + 2);
  for (std::uint64_t k = 0; k < extra; ++k)
    g.edges.push_back({static_cast<std::uint32_t>(uniform(n)), static_cast<std::uint32_t>(uniform(n))});
  const std::uint64_t repeats = uniform(3);
  for (std::uint64_t k = 0; k < repeats && !g.edges.empty(); ++k) {
    auto e = g.edges[uniform(g.edges.size())];
    if (uniform(2)) std::swap(e[0], e[1]);
    g.edges.push_back(e);
  }
  std::shuffle(g.edges.begin(), g.edges.end(), rng);
  return g;
}

}  // namespace sfx::testing
