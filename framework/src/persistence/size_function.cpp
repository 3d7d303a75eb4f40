#include <sfx/persistence.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <sfx/error.hpp>

namespace sfx {

namespace {

std::string format_double(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// Sizes only: finiteness is checked in filtration_order's first pass over φ.
void check_phi(std::size_t node_count, const std::vector<double>& phi) {
  if (phi.size() != node_count)
    throw Error("size_function: the measuring function gave " + std::to_string(phi.size()) +
                " values for a graph of " + std::to_string(node_count) +
                " nodes; it must give exactly one value per node");
  if (node_count > std::numeric_limits<std::uint32_t>::max())
    throw Error("size_function: " + std::to_string(node_count) +
                " nodes is more than the 2^32-1 node ids can address");
}

[[noreturn]] void reject_non_finite(const std::vector<double>& phi) {
  std::size_t i = 0;
  while (std::isfinite(phi[i])) ++i;
  throw Error("size_function: φ(node " + std::to_string(i) + ") = " + format_double(phi[i]) +
              "; measuring functions must return finite values");
}

std::uint32_t add_multiplicity(std::uint32_t a, std::uint32_t b) {
  if (a > std::numeric_limits<std::uint32_t>::max() - b)
    throw Error("size function: merged multiplicity exceeds 2^32-1");
  return a + b;
}

constexpr std::uint32_t kAlive = std::numeric_limits<std::uint32_t>::max();

// Scratch arrays reused across calls: for the small graphs of size functions the allocations
// would cost more than the computation.
struct Workspace {
  struct Entry {
    double value;
    std::uint32_t node;
  };
  struct Edge {
    std::uint32_t later, earlier;  // filtration ranks of the endpoints
  };
  std::vector<Entry> sorted;
  std::vector<Edge> edge, grouped;
  std::vector<std::uint32_t> bucket, rank, start, parent, killed_at;
};

// Not inlined: the caller then holds a plain reference instead of recomputing the TLS address
// (a call into the dynamic loader in a shared library) after every call it makes.
[[gnu::noinline]] Workspace& workspace() {
  thread_local Workspace w;
  return w;
}

// w.sorted = (φ, node) by increasing φ, ties by node index. A bucket sort by value (the bucket
// index is monotone in φ; buckets are filled in index order), then one insertion pass over the
// whole array, which only ever moves entries inside their bucket and keeps equal values in index
// order. Buckets holding more than 32 entries (skewed φ) are sorted first so that the insertion
// pass stays linear. For the few hundred nodes of a size graph this is several times faster
// than a comparison sort, whose branches the data makes unpredictable.
void filtration_order(const std::vector<double>& phi, std::size_t n, Workspace& w) {
  using Entry = Workspace::Entry;
  auto before = [](const Entry& a, const Entry& b) {
    return a.value < b.value || (a.value == b.value && a.node < b.node);
  };
  w.sorted.resize(n);
  double vmin = phi[0], vmax = phi[0];
  bool finite = true;
  for (std::size_t v = 0; v < n; ++v) {  // branch-free, unlike std::minmax_element
    finite &= phi[v] - phi[v] == 0;      // NaN for ±inf and NaN
    vmin = std::min(vmin, phi[v]);
    vmax = std::max(vmax, phi[v]);
  }
  if (!finite) reject_non_finite(phi);
  const double range = vmax - vmin;
  if (n < 8 || !std::isfinite(range) || range == 0) {
    for (std::uint32_t v = 0; v < n; ++v) w.sorted[v] = {phi[v], v};
    if (range != 0) std::sort(w.sorted.begin(), w.sorted.end(), before);
    return;
  }
  // Twice as many buckets as values: fewer shared buckets, fewer moves in the insertion pass.
  const std::size_t buckets = 2 * n;
  const double last = static_cast<double>(buckets - 1);
  const double scale = last / range;
  w.bucket.resize(n);
  w.start.assign(buckets, 0);
  std::uint32_t* start = w.start.data();
  for (std::uint32_t v = 0; v < n; ++v) {
    const double t = std::min((phi[v] - vmin) * scale, last);  // monotone in φ[v]
    const auto b = static_cast<std::uint32_t>(t);
    w.bucket[v] = b;
    ++start[b];
  }
  std::uint32_t crowded = 0, sum = 0;
  for (std::size_t b = 0; b < buckets; ++b) {  // counts -> first slot of each bucket
    const std::uint32_t c = start[b];
    crowded = std::max(crowded, c);
    start[b] = sum;
    sum += c;
  }
  Entry* out = w.sorted.data();
  for (std::uint32_t v = 0; v < n; ++v) out[start[w.bucket[v]]++] = {phi[v], v};  // start[b] -> end of b
  if (crowded > 32)
    for (std::size_t b = 0; b < buckets; ++b) {
      const std::uint32_t s = b == 0 ? 0 : start[b - 1], e = start[b];
      if (e - s > 32) std::sort(out + s, out + e, before);
    }
  for (std::size_t i = 1; i < n; ++i) {
    const Entry e = out[i];
    std::size_t j = i;
    for (; j > 0 && out[j - 1].value > e.value; --j) out[j] = out[j - 1];
    out[j] = e;
  }
}

void canonicalize_trusted(SizeFunction& sf);

// Union-find over filtration ranks with elder linking: the root with the later rank is always
// linked under the earlier one, so a root is the minimum (oldest vertex) of its component and no
// size or "oldest" arrays are needed. A root stops being one exactly when its component dies,
// hence at the end parent[r] == r marks the minima that never died.
template <class EdgeAt>
SizeFunction compute(std::size_t n, std::size_t m, const std::vector<double>& phi, EdgeAt edge_at) {
  SizeFunction sf;
  if (n == 0) return sf;
  Workspace& w = workspace();

  filtration_order(phi, n, w);
  const Workspace::Entry* sorted = w.sorted.data();
  w.rank.resize(n);
  w.parent.resize(n);
  std::uint32_t* parent = w.parent.data();
  for (std::uint32_t r = 0; r < n; ++r) {
    w.rank[sorted[r].node] = r;
    parent[r] = r;
  }
  const std::uint32_t* rank = w.rank.data();

  // The edges as (rank of the later endpoint, rank of the earlier one), grouped by the rank at
  // which they enter with a counting sort.
  using Edge = Workspace::Edge;
  w.edge.resize(m);
  w.grouped.resize(m);
  w.start.assign(n, 0);
  std::uint32_t* start = w.start.data();
  Edge* edge = w.edge.data();
  // Endpoints are checked after the pass (clamped meanwhile) so that the pass has no branch.
  std::uint32_t largest = 0;
  const auto clamp = static_cast<std::uint32_t>(n - 1);
  // Large graphs only count here and recompute the ranks in the scatter: not writing and
  // rereading the edges measured 30% faster at 300 nodes, but 5% slower on the ~55-node real
  // size graphs, which keep the edge array.
  const bool keep_edges = m < 192;
  for (std::size_t k = 0; k < m; ++k) {
    auto [u, v] = edge_at(k);
    largest = std::max(largest, std::max(u, v));
    const std::uint32_t ru = rank[std::min(u, clamp)], rv = rank[std::min(v, clamp)];
    if (keep_edges) {
      edge[k] = {std::max(ru, rv), std::min(ru, rv)};
      ++start[edge[k].later];
    } else {
      ++start[std::max(ru, rv)];
    }
  }
  if (largest >= n)
    for (std::size_t k = 0; k < m; ++k) {
      auto [u, v] = edge_at(k);
      if (u >= n || v >= n)
        throw Error("size_function: edge " + std::to_string(k) + " joins nodes " + std::to_string(u) + " and " +
                    std::to_string(v) + ", but the graph has only " + std::to_string(n) + " nodes (ids 0.." +
                    std::to_string(n - 1) + ")");
    }
  std::uint32_t sum = 0;
  for (std::size_t r = 0; r < n; ++r) {  // counts -> first slot of each group
    const std::uint32_t c = start[r];
    start[r] = sum;
    sum += c;
  }
  Edge* grouped = w.grouped.data();
  if (keep_edges) {
    for (std::size_t k = 0; k < m; ++k) grouped[start[edge[k].later]++] = edge[k];
  } else {
    for (std::size_t k = 0; k < m; ++k) {
      auto [u, v] = edge_at(k);  // all < n: checked above
      const std::uint32_t later = std::max(rank[u], rank[v]);
      grouped[start[later]++] = {later, std::min(rank[u], rank[v])};
    }
  }

  // killed_at[r] is only meaningful once r is no longer a root, so it needs no initialisation.
  w.killed_at.resize(n);
  std::uint32_t* killed_at = w.killed_at.data();

  // A component's minimum dies at most once, so each death is recorded at the rank of the
  // minimum (killed_at = rank of the edge's later endpoint): reading them in rank order yields
  // the cornerpoints sorted by birth for free. One flat loop over the edges in entry order, with
  // selects instead of branches where the data would make them unpredictable.
  std::uint32_t current = kAlive, root = 0, deaths = 0;
  for (std::size_t e = 0; e < m; ++e) {
    const std::uint32_t r = grouped[e].later;
    root = r != current ? r : root;  // a vertex enters as a singleton
    current = r;
    // find: two hops without branching (a root is its own parent), path halving beyond (rare),
    // then both hopped-over nodes point at the root.
    const std::uint32_t b0 = grouped[e].earlier, b1 = parent[b0];
    std::uint32_t b = parent[b1];
    while (parent[b] != b) b = parent[b] = parent[parent[b]];
    parent[b0] = b;
    parent[b1] = b;
    if (b == root) continue;  // self-loop, repeated edge or cycle
    const std::uint32_t young = std::max(root, b), old = std::min(root, b);
    killed_at[young] = r;
    parent[young] = old;
    root = old;
    ++deaths;
  }

  // Cornerpoints (positive persistence only) in rank order of their birth, written straight into
  // the result and compacted without branching on the data.
  auto& points = sf.cornerpoints;
  points.resize(deaths + 1);  // + 1: the slot a dropped entry is written to
  Cornerpoint* pts = points.data();
  std::size_t count = 0;
  bool ties = false;
  double previous = 0;
  for (std::uint32_t r = 0; r < n; ++r) {
    const bool dead = parent[r] != r;
    const double x = sorted[r].value, y = sorted[dead ? killed_at[r] : r].value;
    pts[count] = {x, y, 1};
    const bool keep = dead & (x < y);
    ties |= keep & (count > 0) & (x == previous);
    previous = keep ? x : previous;
    count += keep;
  }
  points.resize(count);
  // The minima that never died, in rank order: the cornerlines sorted by x.
  for (std::uint32_t r = 0; r < n; ++r) {
    if (parent[r] != r) continue;
    const double x = sorted[r].value;
    if (!sf.cornerlines.empty() && sf.cornerlines.back().x == x)
      sf.cornerlines.back().multiplicity = add_multiplicity(sf.cornerlines.back().multiplicity, 1);
    else
      sf.cornerlines.push_back({x, 1});
  }
  // Equal births (ties in φ): sort each run by death and merge equal points.
  if (ties) canonicalize_trusted(sf);
  return sf;
}

// Sorts, merges and drops; entries are known to be finite with x <= y.
void canonicalize_trusted(SizeFunction& sf) {
  auto& pts = sf.cornerpoints;
  pts.erase(std::remove_if(pts.begin(), pts.end(),
                           [](const Cornerpoint& p) { return p.multiplicity == 0 || p.x == p.y; }),
            pts.end());
  std::sort(pts.begin(), pts.end(), [](const Cornerpoint& a, const Cornerpoint& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  std::size_t out = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (out > 0 && pts[out - 1].x == pts[i].x && pts[out - 1].y == pts[i].y)
      pts[out - 1].multiplicity = add_multiplicity(pts[out - 1].multiplicity, pts[i].multiplicity);
    else
      pts[out++] = pts[i];
  }
  pts.resize(out);

  auto& lines = sf.cornerlines;
  lines.erase(std::remove_if(lines.begin(), lines.end(), [](const Cornerline& l) { return l.multiplicity == 0; }),
              lines.end());
  auto by_x = [](const Cornerline& a, const Cornerline& b) { return a.x < b.x; };
  if (!std::is_sorted(lines.begin(), lines.end(), by_x)) std::sort(lines.begin(), lines.end(), by_x);
  out = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (out > 0 && lines[out - 1].x == lines[i].x)
      lines[out - 1].multiplicity = add_multiplicity(lines[out - 1].multiplicity, lines[i].multiplicity);
    else
      lines[out++] = lines[i];
  }
  lines.resize(out);
}

}  // namespace

SizeFunction size_function(std::size_t node_count,
                           const std::vector<std::array<std::uint32_t, 2>>& edges,
                           const std::vector<double>& phi) {
  check_phi(node_count, phi);
  return compute(node_count, edges.size(), phi, [&](std::size_t k) { return edges[k]; });
}

SizeFunction size_function(const SkeletalGraph& graph, const std::vector<double>& phi) {
  check_phi(graph.nodes.size(), phi);
  return compute(graph.nodes.size(), graph.arcs.size(), phi, [&](std::size_t k) {
    return std::array<std::uint32_t, 2>{graph.arcs[k].lower, graph.arcs[k].upper};
  });
}

void validate_size_function(const SizeFunction& sf, const std::string& context) {
  for (std::size_t i = 0; i < sf.cornerpoints.size(); ++i) {
    const auto& p = sf.cornerpoints[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || p.x > p.y)
      throw Error(context + ": cornerpoint " + std::to_string(i) + " is (" + format_double(p.x) + ", " +
                  format_double(p.y) +
                  "); a cornerpoint needs finite coordinates with x <= y (a component that never "
                  "dies is a cornerline, not a point at infinity)");
  }
  for (std::size_t i = 0; i < sf.cornerlines.size(); ++i)
    if (!std::isfinite(sf.cornerlines[i].x))
      throw Error(context + ": cornerline " + std::to_string(i) + " is at x = " +
                  format_double(sf.cornerlines[i].x) + "; a cornerline needs a finite abscissa");
}

void canonicalize(SizeFunction& sf) {
  validate_size_function(sf, "size function");
  canonicalize_trusted(sf);
}

std::size_t cornerpoint_count(const SizeFunction& sf) {
  std::size_t n = 0;
  for (const auto& p : sf.cornerpoints) n += p.multiplicity;
  return n;
}

std::size_t cornerline_count(const SizeFunction& sf) {
  std::size_t n = 0;
  for (const auto& l : sf.cornerlines) n += l.multiplicity;
  return n;
}

}  // namespace sfx
