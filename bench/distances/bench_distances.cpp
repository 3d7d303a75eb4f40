// bench_distances: sfx's matching distance, size functions and distance matrices beside the
// peers (Hera and GUDHI exact bottleneck distances, GUDHI persistent cohomology), as ratios.
//
//   bench_distances [--quick]
//
// Targets: matching >= 20x faster than GUDHI exact and >= 50x faster than Hera exact at 5-50
// points with identical results; size functions >= 20x faster than GUDHI; a 400 x 400 matrix of
// diagrams with 10-20 points in < 0.2 s on 2 threads. Times are the best of 3 batches.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <sfx/distances.hpp>
#include <sfx/persistence.hpp>

#include "peers.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// Seconds per call of `batch` (which performs `calls` calls), best of 3 runs of at least
// `min_seconds` each.
double seconds_per_call(const std::function<void()>& batch, std::size_t calls, double min_seconds) {
  double best = 1e300;
  for (int run = 0; run < 3; ++run) {
    std::size_t repeats = 0;
    const auto start = Clock::now();
    double elapsed = 0;
    do {
      batch();
      ++repeats;
      elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    } while (elapsed < min_seconds);
    best = std::min(best, elapsed / double(repeats * calls));
  }
  return best;
}

// A size-function-like diagram: births spread over [0, 1], persistence mostly small with a few
// large points, one cornerline.
sfx::SizeFunction random_diagram(std::mt19937_64& rng, std::size_t points) {
  std::uniform_real_distribution<double> unit(0, 1);
  sfx::SizeFunction sf;
  for (std::size_t k = 0; k < points; ++k) {
    const double x = unit(rng), u = unit(rng);
    sf.cornerpoints.push_back({x, x + 0.6 * u * u * u + 1e-3, 1});
  }
  sf.cornerlines.push_back({unit(rng) * 0.1, 1});
  sfx::canonicalize(sf);
  return sf;
}

bench::Diagram to_pairs(const sfx::SizeFunction& sf) {
  bench::Diagram d;
  for (const auto& p : sf.cornerpoints)
    for (std::uint32_t k = 0; k < p.multiplicity; ++k) d.emplace_back(p.x, p.y);
  for (const auto& l : sf.cornerlines)
    for (std::uint32_t k = 0; k < l.multiplicity; ++k) d.emplace_back(l.x, INFINITY);
  return d;
}

struct Graph {
  std::size_t n;
  std::vector<std::array<std::uint32_t, 2>> edges;
  std::vector<double> phi;
};

// Like a skeletal graph: a random tree (each node attached to a recent one: long branches)
// with a few extra arcs (handles), φ continuous.
Graph random_size_graph(std::mt19937_64& rng, std::size_t n) {
  Graph g{n, {}, {}};
  std::uniform_real_distribution<double> unit(0, 1);
  for (std::size_t v = 0; v < n; ++v) g.phi.push_back(unit(rng));
  for (std::uint32_t v = 1; v < n; ++v) {
    const std::uint32_t back = 1 + static_cast<std::uint32_t>(rng() % std::min<std::uint32_t>(v, 8));
    g.edges.push_back({v - back, v});
  }
  for (std::size_t k = 0; k < n / 50; ++k)
    g.edges.push_back({static_cast<std::uint32_t>(rng() % n), static_cast<std::uint32_t>(rng() % n)});
  return g;
}

bool same_multiset(bench::Diagram peer, const sfx::SizeFunction& sf) {
  bench::Diagram ours = to_pairs(sf);
  std::sort(peer.begin(), peer.end());
  std::sort(ours.begin(), ours.end());
  return peer == ours;
}

const char* verdict(bool ok) { return ok ? "ok" : "MISS"; }

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else {
      std::fprintf(stderr, "bench_distances: unknown argument '%s'\nusage: bench_distances [--quick]\n", argv[i]);
      return 2;
    }
  }
  const double min_seconds = quick ? 0.01 : 0.2;
  std::mt19937_64 rng(2024);
  bool all_ok = true;

  std::printf("sfx bench_distances%s\n\n", quick ? " (--quick: few repetitions, times are rough)" : "");
  std::printf("Matching distance, time per pair (random size-function-like diagrams + 1 cornerline)\n");
  std::printf("%7s %11s %11s %11s %9s %9s %12s\n", "points", "sfx us", "Hera us", "GUDHI us", "Hera/sfx",
              "GUDHI/sfx", "max |diff|");
  for (std::size_t points : {5, 10, 20, 50, 200}) {
    const std::size_t pairs = points >= 200 ? (quick ? 2 : 6) : (quick ? 10 : 40);
    std::vector<sfx::SizeFunction> a, b;
    std::vector<bench::Diagram> pa, pb;
    for (std::size_t k = 0; k < pairs; ++k) {
      a.push_back(random_diagram(rng, points));
      b.push_back(random_diagram(rng, points));
      pa.push_back(to_pairs(a.back()));
      pb.push_back(to_pairs(b.back()));
    }
    double deviation = 0;
    for (std::size_t k = 0; k < pairs; ++k) {
      const double ours = sfx::matching_distance(a[k], b[k]);
      deviation = std::max({deviation, std::fabs(ours - bench::hera_bottleneck_exact(pa[k], pb[k])),
                            std::fabs(ours - bench::gudhi_bottleneck_exact(pa[k], pb[k]))});
    }
    volatile double sink = 0;
    const double t_sfx = seconds_per_call([&] {
      for (std::size_t k = 0; k < pairs; ++k) sink = sink + sfx::matching_distance(a[k], b[k]);
    }, pairs, min_seconds);
    const double peer_seconds = points >= 200 ? min_seconds / 4 : min_seconds;
    const double t_hera = seconds_per_call([&] {
      for (std::size_t k = 0; k < pairs; ++k) sink = sink + bench::hera_bottleneck_exact(pa[k], pb[k]);
    }, pairs, peer_seconds);
    const double t_gudhi = seconds_per_call([&] {
      for (std::size_t k = 0; k < pairs; ++k) sink = sink + bench::gudhi_bottleneck_exact(pa[k], pb[k]);
    }, pairs, peer_seconds);
    const bool identical = deviation <= 1e-12;
    std::printf("%7zu %11.3f %11.3f %11.3f %8.1fx %8.1fx %12.1e %s\n", points, t_sfx * 1e6, t_hera * 1e6,
                t_gudhi * 1e6, t_hera / t_sfx, t_gudhi / t_sfx, deviation, identical ? "" : "DIFFERENT");
    all_ok = all_ok && identical;
    if (points <= 50 && !quick) all_ok = all_ok && t_hera / t_sfx >= 50 && t_gudhi / t_sfx >= 20;
  }
  std::printf("targets at 5-50 points: Hera/sfx >= 50x, GUDHI/sfx >= 20x, identical results\n\n");

  {
    const std::size_t nodes = 300, count = quick ? 20 : 100;
    std::vector<Graph> graphs;
    for (std::size_t k = 0; k < count; ++k) graphs.push_back(random_size_graph(rng, nodes));
    bool identical = true;
    std::size_t entries = 0;
    for (const auto& g : graphs) {
      const auto sf = sfx::size_function(g.n, g.edges, g.phi);
      identical = identical && same_multiset(bench::gudhi_size_function(g.n, g.edges, g.phi), sf);
      entries += sf.cornerpoints.size();
    }
    volatile std::size_t sink = 0;
    const double t_sfx = seconds_per_call([&] {
      for (const auto& g : graphs) sink = sink + sfx::size_function(g.n, g.edges, g.phi).cornerpoints.size();
    }, count, min_seconds);
    const double t_gudhi = seconds_per_call([&] {
      for (const auto& g : graphs) sink = sink + bench::gudhi_size_function(g.n, g.edges, g.phi).size();
    }, count, min_seconds);
    std::printf("Size function of a tree-like size graph (%zu nodes, ~%zu cornerpoints), time per graph\n", nodes,
                entries / count);
    std::printf("%11s %11s %9s %10s\n", "sfx us", "GUDHI us", "GUDHI/sfx", "identical");
    std::printf("%11.2f %11.2f %8.1fx %10s  (target >= 20x: %s)\n\n", t_sfx * 1e6, t_gudhi * 1e6, t_gudhi / t_sfx,
                identical ? "yes" : "NO", verdict(t_gudhi / t_sfx >= 20));
    all_ok = all_ok && identical && (quick || t_gudhi / t_sfx >= 20);
  }

  {
    const std::size_t models = quick ? 100 : 400;
    std::vector<sfx::SizeFunction> fns;
    for (std::size_t k = 0; k < models; ++k) fns.push_back(random_diagram(rng, 10 + rng() % 11));
    sfx::DistanceMatrix m1, m2;
    const double t2 = seconds_per_call([&] { m2 = sfx::distance_matrix(fns, sfx::matching_distance, 2); }, 1,
                                       quick ? 0.0 : 0.5);
    const double t1 = seconds_per_call([&] { m1 = sfx::distance_matrix(fns, sfx::matching_distance, 1); }, 1,
                                       quick ? 0.0 : 0.5);
    const bool same = m1.values == m2.values;
    std::printf("Distance matrix %zu x %zu (matching distance, diagrams of 10-20 points)\n", models, models);
    std::printf("%12s %12s %12s %10s\n", "1 thread s", "2 threads s", "us / pair", "identical");
    std::printf("%12.4f %12.4f %12.3f %10s  (target 400x400 < 0.2 s on 2 threads: %s)\n", t1, t2,
                t2 * 1e6 / double(models * (models - 1) / 2), same ? "yes" : "NO",
                quick ? "not measured" : verdict(t2 < 0.2));
    all_ok = all_ok && same && (quick || t2 < 0.2);
  }
  if (!all_ok) std::printf("\nsome targets were missed or results differed\n");
  // In quick mode only correctness decides the exit status (timings on a CI runner are noise).
  return all_ok ? 0 : 1;
}
