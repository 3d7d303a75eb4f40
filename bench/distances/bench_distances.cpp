// bench_distances: sfx's matching and Wasserstein distances, size functions and distance matrices
// beside the peers (Hera and GUDHI exact bottleneck distances, Hera's Wasserstein auction and an
// exact Hungarian reference, GUDHI persistent cohomology), as ratios, on random diagrams and on
// the size graphs of real SHREC 2007 meshes (computed here with the framework: load, mapping f1
// and f3, G^f with 15 levels, measuring functions, size function).
//
//   bench_distances [--quick] [--dataset DIR] [--meshes N]
//
// Targets: matching >= 20x faster than GUDHI exact and >= 50x faster than Hera exact at 5-50
// points with identical results; W1 and W2 >= 20x faster than Hera (relative error 0.01) at 5-50
// points and on real diagrams, equal to the exact value to 1e-12; size functions >= 20x faster
// than GUDHI (simplex tree + persistence, the same work); a 400 x 400 matrix of diagrams in
// < 0.2 s on 2 threads. Times are the best of 3 batches (size functions: of 5, alternating sfx
// and GUDHI). Every comparison is also a differential check: the results must be identical (for
// Wasserstein: exact, Hera within its error), and the exit status is 1 if any differs (or,
// without --quick, a target is missed).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <sfx/persistence/distances.hpp>
#include <sfx/persistence/persistence.hpp>

#include "bench_support.hpp"
#include "peers.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// Seconds per call of one run of `batch` (which performs `calls` calls), repeated for at least
// `min_seconds`.
double one_run(const std::function<void()>& batch, std::size_t calls, double min_seconds) {
  std::size_t repeats = 0;
  const auto start = Clock::now();
  double elapsed = 0;
  do {
    batch();
    ++repeats;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < min_seconds);
  return elapsed / double(repeats * calls);
}

// Seconds per call of `batch`, best of 3 runs of at least `min_seconds` each.
double seconds_per_call(const std::function<void()>& batch, std::size_t calls, double min_seconds) {
  double best = 1e300;
  for (int run = 0; run < 3; ++run) best = std::min(best, one_run(batch, calls, min_seconds));
  return best;
}

// Seconds per call of `a` and of `b` (each performs `calls` calls), best of `rounds` runs of at
// least `min_seconds` each, alternating a and b: on a shared machine the load changes from one
// second to the next, and a ratio of two times is only fair if both saw the same load.
std::pair<double, double> seconds_per_call_alternating(const std::function<void()>& a, const std::function<void()>& b,
                                                       std::size_t calls, double min_seconds, int rounds) {
  double best_a = 1e300, best_b = 1e300;
  for (int round = 0; round < rounds; ++round) {
    best_a = std::min(best_a, one_run(a, calls, min_seconds));
    best_b = std::min(best_b, one_run(b, calls, min_seconds));
  }
  return {best_a, best_b};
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

// One row of a matching-distance table: sfx, Hera and GUDHI on the same pairs, with the largest
// difference between sfx and either peer (a differential check).
struct MatchingRow {
  double sfx = 0, hera = 0, gudhi = 0, deviation = 0;
  double deviation_hera = 0, deviation_gudhi = 0;  // max |sfx - peer| per peer
  std::string worst;                               // the pair with the largest deviation, if any
  // Pairs where GUDHI 3.7's "exact" bottleneck (Debian 12) returns MORE than sfx and Hera agree
  // on: its Graph_matching::multi_augment() gives up early on an augmenting path and so misses
  // the optimal matching (fixed upstream in GUDHI PR #1367, "Fix bottleneck distance asymmetry").
  // A larger value from a min-over-matchings can only be a missed matching; such pairs are
  // counted, not treated as sfx errors. A smaller GUDHI value would be.
  std::size_t gudhi_overestimates = 0;
  double gudhi_overestimate_max = 0;
};

MatchingRow time_matching(const std::vector<sfx::SizeFunction>& a, const std::vector<sfx::SizeFunction>& b,
                          double min_seconds, double peer_seconds) {
  const std::size_t pairs = a.size();
  std::vector<bench::Diagram> pa, pb;
  for (std::size_t k = 0; k < pairs; ++k) {
    pa.push_back(to_pairs(a[k]));
    pb.push_back(to_pairs(b[k]));
  }
  MatchingRow row;
  for (std::size_t k = 0; k < pairs; ++k) {
    const double ours = sfx::matching_distance(a[k], b[k]);
    const double hera = bench::hera_bottleneck_exact(pa[k], pb[k]), gudhi = bench::gudhi_bottleneck_exact(pa[k], pb[k]);
    const bool gudhi_missed_matching = gudhi > ours + 1e-12 && std::fabs(ours - hera) <= 1e-12;
    if (gudhi_missed_matching) {
      ++row.gudhi_overestimates;
      row.gudhi_overestimate_max = std::max(row.gudhi_overestimate_max, gudhi - ours);
    }
    const double dev = std::max(std::fabs(ours - hera), gudhi_missed_matching ? 0.0 : std::fabs(ours - gudhi));
    row.deviation_hera = std::max(row.deviation_hera, std::fabs(ours - hera));
    if (!gudhi_missed_matching) row.deviation_gudhi = std::max(row.deviation_gudhi, std::fabs(ours - gudhi));
    if (dev > row.deviation) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "pair %zu (%zu and %zu points): sfx %.17g, Hera %.17g, GUDHI %.17g", k,
                    pa[k].size(), pb[k].size(), ours, hera, gudhi);
      row.worst = buf;
    }
    row.deviation = std::max(row.deviation, dev);
  }
  volatile double sink = 0;
  row.sfx = seconds_per_call(
      [&] {
        for (std::size_t k = 0; k < pairs; ++k) sink = sink + sfx::matching_distance(a[k], b[k]);
      },
      pairs, min_seconds);
  row.hera = seconds_per_call(
      [&] {
        for (std::size_t k = 0; k < pairs; ++k) sink = sink + bench::hera_bottleneck_exact(pa[k], pb[k]);
      },
      pairs, peer_seconds);
  row.gudhi = seconds_per_call(
      [&] {
        for (std::size_t k = 0; k < pairs; ++k) sink = sink + bench::gudhi_bottleneck_exact(pa[k], pb[k]);
      },
      pairs, peer_seconds);
  return row;
}

void print_matching_header() {
  std::printf("%-22s %11s %11s %11s %9s %9s %12s\n", "points", "sfx us", "Hera us", "GUDHI us", "Hera/sfx", "GUDHI/sfx",
              "max |diff|");
}

// Summary lines for bench/run_all.sh, printed after the tables.
std::vector<std::string>& summary() {
  static std::vector<std::string> lines;
  return lines;
}

void add_summary(const char* format, ...) __attribute__((format(printf, 1, 2)));
void add_summary(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  summary().push_back(std::string("summary: ") + buf);
}

bool print_matching_row(const std::string& label, const MatchingRow& r, bool judged) {
  const bool identical = r.deviation <= 1e-12;
  std::printf("%-22s %11.3f %11.3f %11.3f %8.1fx %8.1fx %12.1e %s\n", label.c_str(), r.sfx * 1e6, r.hera * 1e6,
              r.gudhi * 1e6, r.hera / r.sfx, r.gudhi / r.sfx, r.deviation, identical ? "" : "DIFFERENT");
  if (!identical)
    std::printf("%22s max |sfx - Hera| %.1e, max |sfx - GUDHI| %.1e; worst %s\n", "", r.deviation_hera,
                r.deviation_gudhi, r.worst.c_str());
  if (r.gudhi_overestimates)
    std::printf(
        "%22s GUDHI exact returned more than sfx = Hera on %zu pairs (by up to %.1e): its known missed-"
        "augmenting-path bug (GUDHI PR #1367), not counted as a difference\n",
        "", r.gudhi_overestimates, r.gudhi_overestimate_max);
  const bool met = identical && r.hera / r.sfx >= 50 && r.gudhi / r.sfx >= 20;
  add_summary(
      "matching %s: sfx / Hera / GUDHI us per pair | %.3f / %.1f / %.1f (%.0fx, %.0fx), max diff %.0e | %s | %s",
      label.c_str(), r.sfx * 1e6, r.hera * 1e6, r.gudhi * 1e6, r.hera / r.sfx, r.gudhi / r.sfx, r.deviation,
      judged ? ">= 50x Hera, >= 20x GUDHI, identical" : "identical",
      judged ? (met ? "met" : "MISSED") : (identical ? "met" : "MISSED"));
  return identical;
}

// One row of a Wasserstein table: sfx, Hera (relative error kHeraDelta) and the exact reference
// (dense Hungarian on the augmented matrix) on the same pairs. GUDHI 3.7 has no C++ Wasserstein
// distance (Persistence_intervals_with_distances::distance throws for any finite power; its
// Python gudhi.wasserstein solves this augmented matrix with POT, gudhi.hera is Hera), so the
// exact reference stands in its column.
constexpr double kHeraDelta = 0.01;

struct WassersteinRow {
  double sfx = 0, hera = 0, exact = 0;
  double deviation = 0;      // max |sfx − exact| / exact
  double hera_over = 0;      // max (Hera − exact) / exact: within kHeraDelta
  double hera_under = 0;     // max (exact − Hera) / exact: rounding only
  std::size_t infinite = 0;  // pairs with different numbers of cornerlines (all +inf)
  bool infinities_agree = true;
  std::string worst;
};

double relative(double value, double exact) { return exact > 0 ? (value - exact) / exact : (value == 0 ? 0 : 1e300); }

WassersteinRow time_wasserstein(const std::vector<sfx::SizeFunction>& a, const std::vector<sfx::SizeFunction>& b,
                                double p, double min_seconds, double peer_seconds) {
  const std::size_t pairs = a.size();
  std::vector<bench::Diagram> pa, pb;
  for (std::size_t k = 0; k < pairs; ++k) {
    pa.push_back(to_pairs(a[k]));
    pb.push_back(to_pairs(b[k]));
  }
  WassersteinRow row;
  for (std::size_t k = 0; k < pairs; ++k) {
    const double ours = sfx::wasserstein_distance(a[k], b[k], p);
    const double hera = bench::hera_wasserstein(pa[k], pb[k], p, kHeraDelta);
    const double exact = bench::exact_wasserstein(pa[k], pb[k], p);
    if (std::isinf(exact) || std::isinf(ours) || std::isinf(hera)) {
      ++row.infinite;
      row.infinities_agree = row.infinities_agree && std::isinf(exact) && std::isinf(ours) && std::isinf(hera);
      continue;
    }
    const double dev = std::fabs(relative(ours, exact));
    row.hera_over = std::max(row.hera_over, relative(hera, exact));
    row.hera_under = std::max(row.hera_under, -relative(hera, exact));
    if (dev > row.deviation) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "pair %zu (%zu and %zu points): sfx %.17g, exact %.17g, Hera %.17g", k,
                    pa[k].size(), pb[k].size(), ours, exact, hera);
      row.worst = buf;
    }
    row.deviation = std::max(row.deviation, dev);
  }
  volatile double sink = 0;
  // sfx and Hera alternate (their ratio is the target, and the machine's load changes), chunk
  // by chunk of at most 40 pairs, best of 5 runs each: on a shared machine a preemption then
  // spoils one chunk's run, not the whole set's.
  const std::size_t chunk = 40, chunks = (pairs + chunk - 1) / chunk;
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t lo = c * chunk, hi = std::min(pairs, lo + chunk);
    const auto [ours, peer] = seconds_per_call_alternating(
        [&] {
          for (std::size_t k = lo; k < hi; ++k) sink = sink + sfx::wasserstein_distance(a[k], b[k], p);
        },
        [&] {
          for (std::size_t k = lo; k < hi; ++k) sink = sink + bench::hera_wasserstein(pa[k], pb[k], p, kHeraDelta);
        },
        hi - lo, min_seconds / double(chunks), 5);
    row.sfx += ours * double(hi - lo) / double(pairs);
    row.hera += peer * double(hi - lo) / double(pairs);
  }
  row.exact = seconds_per_call(
      [&] {
        for (std::size_t k = 0; k < pairs; ++k) sink = sink + bench::exact_wasserstein(pa[k], pb[k], p);
      },
      pairs, peer_seconds);
  return row;
}

void print_wasserstein_header() {
  std::printf("%-25s %11s %11s %11s %9s %9s %12s %12s\n", "points", "sfx us", "Hera us", "exact us", "Hera/sfx",
              "exact/sfx", "sfx vs exact", "Hera - exact");
}

// Returns whether the results are right (sfx exact to rounding, Hera within its error); `met` gets
// whether the speed target holds too.
bool print_wasserstein_row(const std::string& label, const WassersteinRow& r, bool judged, bool& met) {
  const bool exact = r.deviation <= 1e-12 && r.infinities_agree;
  const bool hera_ok = r.hera_over <= kHeraDelta * (1 + 1e-9) && r.hera_under <= 1e-12;
  std::printf("%-25s %11.3f %11.3f %11.3f %8.1fx %8.1fx %12.1e %+12.1e %s%s\n", label.c_str(), r.sfx * 1e6,
              r.hera * 1e6, r.exact * 1e6, r.hera / r.sfx, r.exact / r.sfx, r.deviation,
              r.hera_under > r.hera_over ? -r.hera_under : r.hera_over, exact ? "" : "NOT EXACT ",
              hera_ok ? "" : "HERA OUTSIDE ITS ERROR");
  if (!exact) std::printf("%25s worst %s\n", "", r.worst.c_str());
  if (r.infinite)
    std::printf("%25s %zu pairs +inf (different numbers of cornerlines)%s\n", "", r.infinite,
                r.infinities_agree ? ", for all three" : ": NOT FOR ALL THREE");
  met = exact && hera_ok && r.hera / r.sfx >= 20;
  add_summary(
      "%s: sfx / Hera (delta %g) / exact us per pair | %.3f / %.1f / %.1f (%.0fx, %.0fx), rel. diff %.0e | %s | %s",
      label.c_str(), kHeraDelta, r.sfx * 1e6, r.hera * 1e6, r.exact * 1e6, r.hera / r.sfx, r.exact / r.sfx, r.deviation,
      judged ? ">= 20x Hera, exact" : "exact", (judged ? met : exact && hera_ok) ? "met" : "MISSED");
  return exact && hera_ok;
}

struct SizeFunctionRow {
  double sfx = 0, gudhi = 0;
  bool identical = true;
};

SizeFunctionRow time_size_functions(const std::vector<bench::SizeGraph>& graphs, double min_seconds) {
  SizeFunctionRow row;
  for (const auto& g : graphs)
    row.identical = row.identical && same_multiset(bench::gudhi_size_function(g.nodes, g.edges, g.phi),
                                                   sfx::size_function(g.nodes, g.edges, g.phi));
  // One timer read per batch of all graphs (100-120 calls): its cost is far below the calls'.
  volatile std::size_t sink = 0;
  const auto [ours, peer] = seconds_per_call_alternating(
      [&] {
        for (const auto& g : graphs) sink = sink + sfx::size_function(g.nodes, g.edges, g.phi).cornerpoints.size();
      },
      [&] {
        for (const auto& g : graphs) sink = sink + bench::gudhi_size_function(g.nodes, g.edges, g.phi).size();
      },
      graphs.size(), min_seconds, 5);
  row.sfx = ours;
  row.gudhi = peer;
  return row;
}

struct MatrixRow {
  double one = 0, two = 0;
  bool identical = true;
};

MatrixRow time_matrix(const std::vector<sfx::SizeFunction>& fns, bool quick) {
  sfx::DistanceMatrix m1, m2;
  MatrixRow row;
  row.two = seconds_per_call([&] { m2 = sfx::distance_matrix(fns, sfx::matching_distance, 2); }, 1, quick ? 0.0 : 0.5);
  row.one = seconds_per_call([&] { m1 = sfx::distance_matrix(fns, sfx::matching_distance, 1); }, 1, quick ? 0.0 : 0.5);
  row.identical = m1.values == m2.values;
  return row;
}

std::size_t points_of(const sfx::SizeFunction& sf) { return sfx::cornerpoint_count(sf) + sfx::cornerline_count(sf); }

}  // namespace

int main(int argc, char** argv) try {
  bool quick = false;
  std::string dataset = SFX_BENCH_DATASET_DIR;
  std::size_t mesh_count = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      quick = true;
    } else if (a == "--dataset" && i + 1 < argc) {
      dataset = argv[++i];
    } else if (a == "--meshes" && i + 1 < argc) {
      mesh_count = std::max<std::size_t>(2, std::stoul(argv[++i]));
    } else {
      std::fprintf(stderr,
                   "bench_distances: unknown or incomplete argument '%s'\n"
                   "usage: bench_distances [--quick] [--dataset DIR] [--meshes N]\n",
                   argv[i]);
      return 2;
    }
  }
  if (quick) mesh_count = std::min<std::size_t>(mesh_count, 3);
  const double min_seconds = quick ? 0.01 : 0.2;
  std::mt19937_64 rng(2024);
  bool all_ok = true;

  std::printf("sfx bench_distances%s\n\n", quick ? " (--quick: few repetitions, times are rough)" : "");
  std::printf("Matching distance, time per pair: random size-function-like diagrams + 1 cornerline\n");
  print_matching_header();
  for (std::size_t points : {5, 10, 20, 50, 200}) {
    const std::size_t pairs = points >= 200 ? (quick ? 2 : 6) : (quick ? 10 : 40);
    std::vector<sfx::SizeFunction> a, b;
    for (std::size_t k = 0; k < pairs; ++k) {
      a.push_back(random_diagram(rng, points));
      b.push_back(random_diagram(rng, points));
    }
    const MatchingRow r = time_matching(a, b, min_seconds, points >= 200 ? min_seconds / 4 : min_seconds);
    all_ok = print_matching_row(std::to_string(points) + " points", r, points <= 50) && all_ok;
    if (points <= 50 && !quick) all_ok = all_ok && r.hera / r.sfx >= 50 && r.gudhi / r.sfx >= 20;
  }

  // Real size graphs: meshes spread over the dataset's classes and sizes.
  const std::vector<bench::DatasetEntry> entries = bench::read_stats(dataset);
  std::vector<std::string> files;
  for (std::size_t i : bench::spread(entries.size(), mesh_count)) files.push_back(entries[i].file);
  const std::vector<std::string> mappings{"barycenter-distance", "integral-geodesic"};
  const std::vector<std::string> measurings{"area", "radius-avg", "boundary-up-length"};
  const double t0 = bench::wall_seconds();
  const std::vector<bench::SizeGraph> graphs = bench::real_size_graphs(dataset, files, mappings, measurings);
  const double t_graphs = bench::wall_seconds() - t0;
  // Diagrams per descriptor (mapping/measuring), one per mesh, in mesh order.
  const std::size_t descriptors = mappings.size() * measurings.size();
  std::vector<std::vector<sfx::SizeFunction>> by_descriptor(descriptors);
  std::size_t nodes = 0, arcs = 0, real_points = 0;
  for (std::size_t k = 0; k < graphs.size(); ++k) {
    by_descriptor[k % descriptors].push_back(sfx::size_function(graphs[k].nodes, graphs[k].edges, graphs[k].phi));
    nodes += graphs[k].nodes;
    arcs += graphs[k].edges.size();
    real_points += points_of(by_descriptor[k % descriptors].back());
  }
  // Pairs of meshes under the same descriptor (the pairs a distance matrix compares).
  std::vector<sfx::SizeFunction> ra, rb;
  for (const auto& d : by_descriptor)
    for (std::size_t x = 0; x < d.size(); ++x)
      for (std::size_t y = x + 1; y < d.size(); ++y) {
        ra.push_back(d[x]);
        rb.push_back(d[y]);
      }
  std::printf(
      "%-22s (%zu pairs of %zu meshes x {f1, f3} x {area, radius-avg, boundary-up-length}; %.1f s to "
      "compute)\n",
      "real SHREC diagrams", ra.size(), files.size(), t_graphs);
  const MatchingRow real = time_matching(ra, rb, min_seconds, min_seconds);
  char label[64];
  std::snprintf(label, sizeof label, "real, mean %.1f pts", double(real_points) / double(graphs.size()));
  all_ok = print_matching_row(label, real, true) && all_ok;
  std::printf("targets at 5-50 points: Hera/sfx >= 50x, GUDHI/sfx >= 20x, identical results\n\n");

  // Wasserstein: the plugin's default ground norm (max-norm), W1 and W2, the same kinds of pairs.
  std::printf(
      "Wasserstein distance W1 and W2 (max-norm ground metric), time per pair: random size-function-like "
      "diagrams + 1 cornerline, then the real pairs above\n"
      "(Hera: auction, relative error %g; exact: dense Hungarian on the augmented matrix, standing in for "
      "GUDHI, which has no C++ Wasserstein; columns 'sfx vs exact' = max |sfx - exact| / exact, "
      "'Hera - exact' = max relative excess)\n",
      kHeraDelta);
  print_wasserstein_header();
  {
    std::mt19937_64 wrng(2025);
    for (double p : {1.0, 2.0}) {
      for (std::size_t points : {5, 10, 20, 50, 200}) {
        const std::size_t pairs = points >= 200 ? (quick ? 2 : 6) : (quick ? 10 : 40);
        std::vector<sfx::SizeFunction> a, b;
        for (std::size_t k = 0; k < pairs; ++k) {
          a.push_back(random_diagram(wrng, points));
          b.push_back(random_diagram(wrng, points));
        }
        const WassersteinRow r = time_wasserstein(a, b, p, min_seconds, points >= 200 ? min_seconds / 4 : min_seconds);
        char wlabel[64];
        std::snprintf(wlabel, sizeof wlabel, "W%g %zu points", p, points);
        bool met = false;
        all_ok = print_wasserstein_row(wlabel, r, points <= 50, met) && all_ok;
        if (points <= 50 && !quick) all_ok = all_ok && met;
      }
      char wlabel[64];
      std::snprintf(wlabel, sizeof wlabel, "W%g real, mean %.1f pts", p, double(real_points) / double(graphs.size()));
      const WassersteinRow r = time_wasserstein(ra, rb, p, min_seconds, min_seconds);
      bool met = false;
      all_ok = print_wasserstein_row(wlabel, r, true, met) && all_ok;
      if (!quick) all_ok = all_ok && met;
    }
  }
  std::printf(
      "targets at 5-50 points and on real diagrams: Hera/sfx >= 20x; sfx = exact to 1e-12 (relative); "
      "Hera within its relative error\n\n");

  std::printf("Size function, time per graph: sfx vs GUDHI (Simplex_tree + Z/2 persistent cohomology, dim 0)\n");
  std::printf("%-34s %8s %8s %11s %11s %9s %10s\n", "size graphs", "nodes", "arcs", "sfx us", "GUDHI us", "GUDHI/sfx",
              "identical");
  {
    const std::size_t count = quick ? 20 : 100;
    std::vector<bench::SizeGraph> random;
    for (std::size_t k = 0; k < count; ++k) {
      const Graph g = random_size_graph(rng, 300);
      random.push_back({"random", g.n, g.edges, g.phi});
    }
    const SizeFunctionRow r = time_size_functions(random, min_seconds);
    std::size_t random_arcs = 0;
    for (const auto& g : random) random_arcs += g.edges.size();
    std::printf("%-34s %8d %8.1f %11.2f %11.2f %8.1fx %10s\n", "random tree-like (300 nodes)", 300,
                double(random_arcs) / double(count), r.sfx * 1e6, r.gudhi * 1e6, r.gudhi / r.sfx,
                r.identical ? "yes" : "NO");
    all_ok = all_ok && r.identical && (quick || r.gudhi / r.sfx >= 20);
    add_summary("size function, random 300-node graphs: sfx / GUDHI us | %.2f / %.1f (%.1fx) | >= 20x, identical | %s",
                r.sfx * 1e6, r.gudhi * 1e6, r.gudhi / r.sfx, r.identical && r.gudhi / r.sfx >= 20 ? "met" : "MISSED");
    const SizeFunctionRow s = time_size_functions(graphs, min_seconds);
    std::printf("%-34s %8.1f %8.1f %11.2f %11.2f %8.1fx %10s\n", "real SHREC G^f (mean size)",
                double(nodes) / double(graphs.size()), double(arcs) / double(graphs.size()), s.sfx * 1e6, s.gudhi * 1e6,
                s.gudhi / s.sfx, s.identical ? "yes" : "NO");
    all_ok = all_ok && s.identical && (quick || s.gudhi / s.sfx >= 20);
    add_summary("size function, real G^f (%.0f nodes): sfx / GUDHI us | %.2f / %.1f (%.1fx) | >= 20x, identical | %s",
                double(nodes) / double(graphs.size()), s.sfx * 1e6, s.gudhi * 1e6, s.gudhi / s.sfx,
                s.identical && s.gudhi / s.sfx >= 20 ? "met" : "MISSED");
    std::printf("target >= 20x GUDHI with identical results: %s\n\n",
                quick ? "not judged (--quick)"
                      : verdict(r.identical && s.identical && r.gudhi / r.sfx >= 20 && s.gudhi / s.sfx >= 20));
  }

  {
    const std::size_t models = quick ? 100 : 400;
    std::vector<sfx::SizeFunction> random, real_fns;
    for (std::size_t k = 0; k < models; ++k) random.push_back(random_diagram(rng, 10 + rng() % 11));
    // Real diagrams of f3/radius-avg (descriptor 4), cycled to `models`.
    const auto& source = by_descriptor[1 * measurings.size() + 1];
    for (std::size_t k = 0; k < models; ++k) real_fns.push_back(source[k % source.size()]);
    std::printf("Distance matrix %zu x %zu (matching distance)\n", models, models);
    std::printf("%-34s %12s %12s %12s %10s\n", "diagrams", "1 thread s", "2 threads s", "us / pair", "identical");
    bool met = true;
    for (int which = 0; which < 2; ++which) {
      const MatrixRow r = time_matrix(which == 0 ? random : real_fns, quick);
      std::printf("%-34s %12.4f %12.4f %12.3f %10s\n",
                  which == 0 ? "random, 10-20 points" : "real f3/radius-avg, cycled", r.one, r.two,
                  r.two * 1e6 / double(models * (models - 1) / 2), r.identical ? "yes" : "NO");
      all_ok = all_ok && r.identical && (quick || r.two < 0.2);
      met = met && r.two < 0.2;
      add_summary("distance matrix %zu x %zu, %s, 2 threads | %.4f s | < 0.2 s (400 x 400) | %s", models, models,
                  which == 0 ? "random 10-20 points" : "real f3/radius-avg", r.two,
                  quick ? "not judged" : (r.two < 0.2 && r.identical ? "met" : "MISSED"));
    }
    std::printf("target 400 x 400 < 0.2 s on 2 threads: %s\n", quick ? "not measured (--quick)" : verdict(met));
  }
  std::printf("peak RSS %.1f MB\n", bench::peak_rss_mb());
  for (const std::string& line : summary()) std::printf("%s\n", line.c_str());
  if (!all_ok) std::printf("\nsome targets were missed or results differed\n");
  // In quick mode only correctness decides the exit status (timings on a CI runner are noise).
  return all_ok ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_distances: %s\n", e.what());
  return 1;
}
