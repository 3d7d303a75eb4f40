// Size functions of size graphs: hand-computed examples, the definition of ℓ(x, y) checked
// directly, invariances, errors, and a differential test against GUDHI's persistent cohomology.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <iostream>  // GUDHI uses std::cout without including it

#include <gudhi/Persistent_cohomology.h>
#include <gudhi/Simplex_tree.h>

#include <sfx/error.hpp>
#include <sfx/persistence/persistence.hpp>

#include "unit/persistence/random_graphs.hpp"

using sfx::Cornerline;
using sfx::Cornerpoint;
using sfx::SizeFunction;
using Edges = std::vector<std::array<std::uint32_t, 2>>;

namespace {

// The formal series computed by GUDHI (dimension-0 persistent cohomology of the lower-star
// filtration, Z/2Z coefficients), in sfx's canonical form.
SizeFunction gudhi_size_function(std::size_t n, const Edges& edges, const std::vector<double>& phi) {
  using SimplexTree = Gudhi::Simplex_tree<>;
  using Field = Gudhi::persistent_cohomology::Field_Zp;
  SimplexTree st;
  for (std::size_t v = 0; v < n; ++v) st.insert_simplex({static_cast<int>(v)}, phi[v]);
  for (const auto& e : edges)
    if (e[0] != e[1])
      st.insert_simplex({static_cast<int>(e[0]), static_cast<int>(e[1])}, std::max(phi[e[0]], phi[e[1]]));
  Gudhi::persistent_cohomology::Persistent_cohomology<SimplexTree, Field> pcoh(st);
  pcoh.init_coefficients(2);
  pcoh.compute_persistent_cohomology(0.0);  // drops intervals of length <= 0
  SizeFunction sf;
  for (const auto& [birth, death] : pcoh.intervals_in_dimension(0)) {
    if (std::isinf(death))
      sf.cornerlines.push_back({birth, 1});
    else
      sf.cornerpoints.push_back({birth, death, 1});
  }
  sfx::canonicalize(sf);
  return sf;
}

// ℓ(x, y) straight from the definition: the number of connected components of the subgraph
// induced by {φ <= y} that contain a node with φ <= x.
std::size_t size_function_value(std::size_t n, const Edges& edges, const std::vector<double>& phi, double x, double y) {
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& e : edges)
    if (phi[e[0]] <= y && phi[e[1]] <= y) parent[find(e[0])] = find(e[1]);
  std::vector<bool> counted(n, false);
  std::size_t count = 0;
  for (std::size_t v = 0; v < n; ++v)
    if (phi[v] <= x && !counted[find(v)]) {
      counted[find(v)] = true;
      ++count;
    }
  return count;
}

// ℓ(x, y) from the formal series: cornerpoints strictly above-left of (x, y) plus cornerlines
// left of x (the representation theorem of size functions).
std::size_t series_value(const SizeFunction& sf, double x, double y) {
  std::size_t count = 0;
  for (const auto& p : sf.cornerpoints)
    if (p.x <= x && p.y > y) count += p.multiplicity;
  for (const auto& l : sf.cornerlines)
    if (l.x <= x) count += l.multiplicity;
  return count;
}

}  // namespace

TEST_CASE("size function of a path: the paper's Figure 1 pattern", "[persistence][size_function]") {
  // A curve seen through φ: minima 1, 2, 3 separated by maxima 5 and 6.
  //   φ:  1 — 5 — 2 — 6 — 3
  // The minimum at 2 is born after 1 and merges at 5; the one at 3 merges at 6; the oldest (1)
  // never dies: cornerpoints (2, 5), (3, 6) and cornerline x = 1.
  const Edges edges{{0, 1}, {1, 2}, {2, 3}, {3, 4}};
  const SizeFunction sf = sfx::size_function(5, edges, {1, 5, 2, 6, 3});
  CHECK(sf.cornerpoints == std::vector<Cornerpoint>{{2, 5, 1}, {3, 6, 1}});
  CHECK(sf.cornerlines == std::vector<Cornerline>{{1, 1}});
}

TEST_CASE("size function of values a few subnormals apart (the bucket scale would be infinite)",
          "[persistence][size_function]") {
  // φ on a path of 10 nodes: minima 0, 2d, 4d, ... separated by maxima, with d the smallest
  // subnormal: the same pattern as with d = 1, scaled.
  const double d = std::numeric_limits<double>::denorm_min();
  Edges edges;
  for (std::uint32_t u = 0; u + 1 < 10; ++u) edges.push_back({u, u + 1});
  std::vector<double> phi(10), ones(10);
  for (int u = 0; u < 10; ++u) {
    ones[static_cast<std::size_t>(u)] = u % 2 ? 20 - u : u;  // 0, 19, 2, 17, 4, 15, 6, 13, 8, 11
    phi[static_cast<std::size_t>(u)] = ones[static_cast<std::size_t>(u)] * d;
  }
  const SizeFunction tiny = sfx::size_function(10, edges, phi);
  const SizeFunction unit = sfx::size_function(10, edges, ones);
  REQUIRE(tiny.cornerpoints.size() == unit.cornerpoints.size());
  for (std::size_t k = 0; k < unit.cornerpoints.size(); ++k) {
    CHECK(tiny.cornerpoints[k].x == unit.cornerpoints[k].x * d);
    CHECK(tiny.cornerpoints[k].y == unit.cornerpoints[k].y * d);
    CHECK(tiny.cornerpoints[k].multiplicity == unit.cornerpoints[k].multiplicity);
  }
  CHECK(tiny.cornerlines == std::vector<Cornerline>{{0, 1}});
}

TEST_CASE("size function merges equal cornerpoints into multiplicities", "[persistence][size_function]") {
  // A star: centre φ = 4, three leaves at 1, 2, 2. The leaves at 2 both die at 4 (the elder
  // rule keeps the leaf at 1): cornerpoint (2, 4) twice.
  const Edges edges{{0, 1}, {0, 2}, {0, 3}};
  const SizeFunction sf = sfx::size_function(4, edges, {4, 1, 2, 2});
  CHECK(sf.cornerpoints == std::vector<Cornerpoint>{{2, 4, 2}});
  CHECK(sf.cornerlines == std::vector<Cornerline>{{1, 1}});
}

TEST_CASE("size function: cycles and components and ties and zero persistence", "[persistence][size_function]") {
  SECTION("a cycle adds nothing in dimension 0") {
    // Square 0-1-2-3-0 with φ = 0, 3, 1, 2: node 2 (φ=1) is born, merges at 2 via node 3.
    const SizeFunction sf = sfx::size_function(4, {{0, 1}, {1, 2}, {2, 3}, {3, 0}}, {0, 3, 1, 2});
    CHECK(sf.cornerpoints == std::vector<Cornerpoint>{{1, 2, 1}});
    CHECK(sf.cornerlines == std::vector<Cornerline>{{0, 1}});
  }
  SECTION("one cornerline per connected component, isolated nodes included") {
    const SizeFunction sf = sfx::size_function(5, {{0, 1}, {2, 3}}, {3, 1, 2, 7, 5});
    CHECK(sf.cornerpoints.empty());  // each edge joins a node to an older component at once
    CHECK(sf.cornerlines == std::vector<Cornerline>{{1, 1}, {2, 1}, {5, 1}});
  }
  SECTION("equal values: zero-persistence pairs are dropped") {
    // Path 2 — 2 — 2: merges happen at the birth value.
    const SizeFunction sf = sfx::size_function(3, {{0, 1}, {1, 2}}, {2, 2, 2});
    CHECK(sf.cornerpoints.empty());
    CHECK(sf.cornerlines == std::vector<Cornerline>{{2, 1}});
  }
  SECTION("self-loops and repeated edges change nothing") {
    const SizeFunction plain = sfx::size_function(3, {{0, 1}, {1, 2}}, {0, 5, 1});
    const SizeFunction noisy = sfx::size_function(3, {{0, 1}, {1, 1}, {2, 1}, {1, 2}, {0, 0}, {0, 1}}, {0, 5, 1});
    CHECK(plain == noisy);
    CHECK(plain.cornerpoints == std::vector<Cornerpoint>{{1, 5, 1}});
  }
  SECTION("empty graph") { CHECK(sfx::size_function(0, {}, {}).empty()); }
}

TEST_CASE("size function obeys the definition of l(x y) on random graphs", "[persistence][size_function]") {
  std::mt19937_64 rng(20240611);
  for (int trial = 0; trial < 300; ++trial) {
    const auto g = sfx::testing::random_size_graph(rng, 1 + trial % 40);
    const SizeFunction sf = sfx::size_function(g.n, g.edges, g.phi);
    // Probe at every φ value and between consecutive ones.
    std::vector<double> probes = g.phi;
    std::sort(probes.begin(), probes.end());
    probes.erase(std::unique(probes.begin(), probes.end()), probes.end());
    const std::size_t k = probes.size();
    for (std::size_t i = 0; i + 1 < k; ++i) probes.push_back(0.5 * (probes[i] + probes[i + 1]));
    probes.push_back(probes.front() - 1);
    for (double x : probes)
      for (double y : probes) {
        if (!(x < y)) continue;
        INFO("trial " << trial << " x=" << x << " y=" << y);
        REQUIRE(series_value(sf, x, y) == size_function_value(g.n, g.edges, g.phi, x, y));
      }
  }
}

TEST_CASE("size function equals GUDHI on 10000 random graphs", "[persistence][size_function][gudhi]") {
  std::mt19937_64 rng(7);
  std::size_t points = 0, lines = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    // Mostly small graphs, some up to 500 nodes.
    const std::size_t n = trial % 100 == 0 ? 300 + trial % 201 : 1 + static_cast<std::size_t>(rng() % 60);
    const auto g = sfx::testing::random_size_graph(rng, n);
    const SizeFunction ours = sfx::size_function(g.n, g.edges, g.phi);
    const SizeFunction peer = gudhi_size_function(g.n, g.edges, g.phi);
    INFO("trial " << trial << ", " << g.n << " nodes, " << g.edges.size() << " edges");
    REQUIRE(ours == peer);
    points += ours.cornerpoints.size();
    lines += ours.cornerlines.size();
  }
  // The generator must exercise both kinds of entries (and multiplicities, see the generator).
  CHECK(points > 10000);
  CHECK(lines > 10000);
}

TEST_CASE("size function: invariance under relabelling and shift and positive scaling",
          "[persistence][size_function]") {
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 200; ++trial) {
    const auto g = sfx::testing::random_size_graph(rng, 2 + trial % 50, /*dyadic_only=*/true);
    const SizeFunction sf = sfx::size_function(g.n, g.edges, g.phi);

    // Relabel the nodes by a random permutation: identical formal series.
    std::vector<std::uint32_t> perm(g.n);
    std::iota(perm.begin(), perm.end(), 0u);
    std::shuffle(perm.begin(), perm.end(), rng);
    Edges edges;
    for (const auto& e : g.edges) edges.push_back({perm[e[0]], perm[e[1]]});
    std::shuffle(edges.begin(), edges.end(), rng);
    std::vector<double> phi(g.n);
    for (std::size_t v = 0; v < g.n; ++v) phi[perm[v]] = g.phi[v];
    REQUIRE(sfx::size_function(g.n, edges, phi) == sf);

    // φ → 4φ − 3 (exact in binary floating point for the generator's values) maps every
    // entry by the same affine map.
    std::vector<double> mapped(g.phi);
    for (double& v : mapped) v = 4 * v - 3;
    SizeFunction expected = sf;
    for (auto& p : expected.cornerpoints) p = {4 * p.x - 3, 4 * p.y - 3, p.multiplicity};
    for (auto& l : expected.cornerlines) l.x = 4 * l.x - 3;
    REQUIRE(sfx::size_function(g.n, g.edges, mapped) == expected);
  }
}

TEST_CASE("size function of a skeletal graph uses its arcs", "[persistence][size_function]") {
  sfx::SkeletalGraph graph;
  graph.nodes.resize(4);
  for (auto [lo, up] : std::vector<std::pair<std::uint32_t, std::uint32_t>>{{0, 1}, {1, 2}, {1, 3}}) {
    sfx::BoundaryComponent arc;
    arc.lower = lo;
    arc.upper = up;
    graph.arcs.push_back(arc);
  }
  // Node 1 is a maximum joining the branches with minima at 0 (φ=1), 2 (φ=2), 3 (φ=0).
  const SizeFunction sf = sfx::size_function(graph, {1, 9, 2, 0});
  CHECK(sf.cornerpoints == std::vector<Cornerpoint>{{1, 9, 1}, {2, 9, 1}});
  CHECK(sf.cornerlines == std::vector<Cornerline>{{0, 1}});
  CHECK_THROWS_AS(sfx::size_function(graph, {1, 2, 3}), sfx::Error);
}

TEST_CASE("size function rejects bad input with specific messages", "[persistence][size_function]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(sfx::size_function(3, {{0, 1}}, {1, 2}), Contains("2 values for a graph of 3 nodes"));
  CHECK_THROWS_WITH(sfx::size_function(2, {{0, 1}}, {1, std::nan("")}), Contains("node 1") && Contains("finite"));
  CHECK_THROWS_WITH(sfx::size_function(2, {{0, 1}}, {std::numeric_limits<double>::infinity(), 0}), Contains("node 0"));
  CHECK_THROWS_WITH(sfx::size_function(2, {{0, 1}, {1, 2}}, {1, 2}),
                    Contains("edge 1 joins nodes 1 and 2") && Contains("only 2 nodes"));
}

TEST_CASE("canonicalize sorts and merges and drops", "[persistence][size_function]") {
  SizeFunction sf;
  sf.cornerpoints = {{3, 4, 1}, {1, 2, 1}, {3, 4, 2}, {5, 5, 1}, {0, 9, 0}};
  sf.cornerlines = {{2, 1}, {1, 1}, {2, 3}, {7, 0}};
  sfx::canonicalize(sf);
  CHECK(sf.cornerpoints == std::vector<Cornerpoint>{{1, 2, 1}, {3, 4, 3}});
  CHECK(sf.cornerlines == std::vector<Cornerline>{{1, 1}, {2, 4}});
  CHECK(sfx::cornerpoint_count(sf) == 4);
  CHECK(sfx::cornerline_count(sf) == 5);

  SizeFunction bad;
  bad.cornerpoints = {{2, 1, 1}};
  CHECK_THROWS_WITH(sfx::canonicalize(bad), Catch::Matchers::Contains("cornerpoint 0 is (2, 1)"));
}
