// The peers of bench_distances, kept in their own translation unit (CGAL/GUDHI/Hera templates).
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace bench {

using Diagram = std::vector<std::pair<double, double>>;

double hera_bottleneck_exact(Diagram& a, Diagram& b);
double gudhi_bottleneck_exact(const Diagram& a, const Diagram& b);

// p-Wasserstein distances, max-norm ground metric, points (x, +inf) matched among themselves
// (peers_wasserstein.cpp). Hera's auction: within relative error `delta` of the distance, from
// above. The exact reference: a dense Hungarian method on the augmented (n + m)-square matrix.
double hera_wasserstein(const Diagram& a, const Diagram& b, double p, double delta);
double exact_wasserstein(const Diagram& a, const Diagram& b, double p);

// Dimension-0 persistence of the lower-star filtration with GUDHI (Simplex_tree + Z/2Z
// cohomology), returned as (birth, death) pairs, death = +inf for essential classes.
Diagram gudhi_size_function(std::size_t n, const std::vector<std::array<std::uint32_t, 2>>& edges,
                            const std::vector<double>& phi);

}  // namespace bench
