#include "peers.hpp"

#include <algorithm>
#include <iostream>  // GUDHI uses std::cout without including it

#include <gudhi/Bottleneck.h>
#include <gudhi/Persistent_cohomology.h>
#include <gudhi/Simplex_tree.h>
#include <hera/bottleneck/bottleneck.h>

namespace bench {

double hera_bottleneck_exact(Diagram& a, Diagram& b) { return hera::bottleneckDistExact(a, b); }

double gudhi_bottleneck_exact(const Diagram& a, const Diagram& b) {
  return Gudhi::persistence_diagram::bottleneck_distance(a, b, 0.0);
}

Diagram gudhi_size_function(std::size_t n, const std::vector<std::array<std::uint32_t, 2>>& edges,
                            const std::vector<double>& phi) {
  using SimplexTree = Gudhi::Simplex_tree<>;
  using Field = Gudhi::persistent_cohomology::Field_Zp;
  SimplexTree st;
  for (std::size_t v = 0; v < n; ++v) st.insert_simplex({static_cast<int>(v)}, phi[v]);
  for (const auto& e : edges)
    if (e[0] != e[1])
      st.insert_simplex({static_cast<int>(e[0]), static_cast<int>(e[1])}, std::max(phi[e[0]], phi[e[1]]));
  Gudhi::persistent_cohomology::Persistent_cohomology<SimplexTree, Field> pcoh(st);
  pcoh.init_coefficients(2);
  pcoh.compute_persistent_cohomology(0.0);
  return pcoh.intervals_in_dimension(0);
}

}  // namespace bench
