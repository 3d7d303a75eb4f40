#include <sfx/persistence/persistence.hpp>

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
    throw Error("size_function: the measuring function gave " + std::to_string(phi.size()) + " values for a graph of " +
                std::to_string(node_count) + " nodes; it must give exactly one value per node");
  if (node_count > std::numeric_limits<std::uint32_t>::max())
    throw Error("size_function: " + std::to_string(node_count) + " nodes is more than the 2^32-1 node ids can address");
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
  std::vector<Entry> sorted;  // n + 1: sorted[0] is a sentinel, see filtration_order
  std::vector<Edge> edge, grouped;
  std::vector<std::uint32_t> bucket, rank, start, parent, killed_at, low;
};

// Not inlined: the caller then holds a plain reference instead of recomputing the TLS address
// (a call into the dynamic loader in a shared library) after every call it makes.
[[gnu::noinline]] Workspace& workspace() {
  thread_local Workspace w;
  return w;
}

// w.sorted[1..n] = (φ, node) by increasing φ, ties by node index. A bucket sort by value (the
// bucket index is monotone in φ; buckets are filled in index order) that inserts each entry into
// its bucket as it is scattered, which keeps equal values in index order. If a bucket holds more
// than 32 entries (skewed φ), the insertion could turn quadratic: such buckets are sorted first
// and one insertion pass follows. For the few hundred nodes of a size graph this is several
// times faster than a comparison sort, whose branches the data makes unpredictable.
void filtration_order(const std::vector<double>& phi, std::size_t n, Workspace& w) {
  using Entry = Workspace::Entry;
  auto before = [](const Entry& a, const Entry& b) {
    return a.value < b.value || (a.value == b.value && a.node < b.node);
  };
  const double* p = phi.data();
  // Four independent lanes: one min/max chain would wait on each instruction's latency.
  double lo[4] = {p[0], p[0], p[0], p[0]}, hi[4] = {p[0], p[0], p[0], p[0]}, z[4] = {0, 0, 0, 0};
  std::size_t v = 0;
  for (; v + 4 <= n; v += 4)
    for (int l = 0; l < 4; ++l) {
      lo[l] = std::min(lo[l], p[v + l]);
      hi[l] = std::max(hi[l], p[v + l]);
      z[l] += p[v + l] - p[v + l];  // NaN for ±inf and NaN
    }
  for (; v < n; ++v) {
    lo[0] = std::min(lo[0], p[v]);
    hi[0] = std::max(hi[0], p[v]);
    z[0] += p[v] - p[v];
  }
  if (!(z[0] + z[1] + z[2] + z[3] == 0)) reject_non_finite(phi);
  const double vmin = std::min(std::min(lo[0], lo[1]), std::min(lo[2], lo[3]));
  const double vmax = std::max(std::max(hi[0], hi[1]), std::max(hi[2], hi[3]));
  const double range = vmax - vmin;
  w.sorted.resize(n + 1);
  Entry* out = w.sorted.data() + 1;
  // Twice as many buckets as values: fewer shared buckets, fewer moves in the insertion.
  const std::size_t buckets = 2 * n;
  const double last = static_cast<double>(buckets - 1);
  const double scale = last / range;  // +inf for a subnormal range: sort instead
  if (n < 8 || !std::isfinite(range) || range == 0 || !std::isfinite(scale)) {
    for (std::uint32_t u = 0; u < n; ++u) out[u] = {p[u], u};
    if (range != 0) std::sort(out, out + n, before);
    return;
  }
  w.bucket.resize(n);
  w.start.resize(buckets);
  std::uint32_t* start = w.start.data();
  std::fill(start, start + buckets, 0u);
  std::uint32_t* bucket = w.bucket.data();
  std::uint32_t crowded = 0;
  for (std::uint32_t u = 0; u < n; ++u) {
    const double t = std::min((p[u] - vmin) * scale, last);  // monotone in φ[u]
    const auto b = static_cast<std::uint32_t>(t);
    bucket[u] = b;
    crowded = std::max(crowded, ++start[b]);
  }
  std::uint32_t sum = 0;
  for (std::size_t b = 0; b < buckets; ++b) {  // counts -> first slot of each bucket
    const std::uint32_t c = start[b];
    start[b] = sum;
    sum += c;
  }
  if (crowded > 32) {
    for (std::uint32_t u = 0; u < n; ++u) out[start[bucket[u]]++] = {p[u], u};  // start[b] -> end of b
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
    return;
  }
  // Each entry is inserted into its bucket as it is scattered. The slots not yet filled hold
  // -inf, as does out[-1], so the scan stops at a bucket's start without knowing it.
  for (std::size_t i = 0; i <= n; ++i) w.sorted[i].value = -std::numeric_limits<double>::infinity();
  for (std::uint32_t u = 0; u < n; ++u) {
    const Entry e{p[u], u};
    Entry* q = out + start[bucket[u]]++;
    // The first step without a branch (most entries move at most once), further ones in a loop.
    const Entry left = q[-1];
    const bool step = left.value > e.value;
    q[0] = step ? left : e;
    q[-1] = step ? e : left;
    q -= step;
    if (q[-1].value > e.value) {
      do {
        q[0] = q[-1];
        --q;
      } while (q[-1].value > e.value);
      q[0] = e;
    }
  }
}

// Size graphs are mostly trees: the flat passes below beat the single union-find loop of large
// graphs up to here (measured on SHREC G^f, ~55 nodes, and random graphs of 55-250 nodes).
constexpr std::size_t kSmallGraph = 128;
// At most this many merge candidates go through the union-find over minima (insertion-sorted).
constexpr std::size_t kFewCandidates = 32;

// The edge between ranks a and b as (later, earlier), with bit operations: the compiler would
// branch on std::max/std::min of the pair, and the data makes that branch unpredictable.
inline Workspace::Edge entry_of(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t later = a ^ ((a ^ b) & (0u - static_cast<std::uint32_t>(a < b)));
  return {later, a ^ b ^ later};
}

// find with path halving: two hops without branching (a root is its own parent), a loop beyond
// (rare), then both hopped-over nodes point at the root.
inline std::uint32_t find_root(std::uint32_t* parent, std::uint32_t x0) {
  const std::uint32_t x1 = parent[x0];
  std::uint32_t x = parent[x1];
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  parent[x0] = x;
  parent[x1] = x;
  return x;
}

template <class EdgeAt>
void check_endpoints(std::size_t n, std::size_t m, std::uint32_t largest, EdgeAt edge_at) {
  if (largest < n) return;
  for (std::size_t k = 0; k < m; ++k) {
    auto [u, v] = edge_at(k);
    if (u >= n || v >= n)
      throw Error("size_function: edge " + std::to_string(k) + " joins nodes " + std::to_string(u) + " and " +
                  std::to_string(v) + ", but the graph has only " + std::to_string(n) + " nodes (ids 0.." +
                  std::to_string(n - 1) + ")");
  }
}

// The union-find below links the root with the later rank under the earlier one, so a root is
// the minimum (oldest vertex) of its component and no size or "oldest" arrays are needed. A
// minimum dies at most once, so its death is recorded at its own rank (killed_at = rank of the
// edge's later endpoint): reading them in rank order yields the cornerpoints sorted by birth for
// free. At the end parent[r] == r marks exactly the minima that never died.

// Small graphs: the merge candidates, as (later rank, earlier rank), compacted to the front of
// `edge` (branch-free), ordered by entry (an insertion sort: there are few) and merged with a
// union-find over the minima only (every other vertex already points at its minimum). Returns
// the number of deaths.
std::uint32_t merge_candidates(std::uint32_t* parent, const std::uint32_t* low, std::uint32_t* killed_at,
                               Workspace::Edge* edge, std::size_t m) {
  using Edge = Workspace::Edge;
  std::size_t candidates = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const Edge e = edge[k];
    edge[candidates] = e;
    candidates += e.earlier != low[e.later];  // the kept edges and their repeats join nothing
  }
  for (std::size_t i = 1; i < candidates; ++i) {
    const Edge e = edge[i];
    std::size_t j = i;
    for (; j > 0 && edge[j - 1].later > e.later; --j) edge[j] = edge[j - 1];
    edge[j] = e;
  }
  std::uint32_t deaths = 0;
  for (std::size_t c = 0; c < candidates; ++c) {
    const std::uint32_t r = edge[c].later;
    const std::uint32_t a = find_root(parent, r), b = find_root(parent, edge[c].earlier);
    const bool merged = a != b;  // else a cycle or a repeated edge
    const std::uint32_t young = std::max(a, b), old = std::min(a, b);
    killed_at[young] = merged ? r : killed_at[young];
    parent[young] = old;
    deaths += merged;
  }
  return deaths;
}

// Many merges (large or random graphs): w.start holds each rank's number of edges entering with
// it; the edges, grouped by entry with a counting sort, go through one flat loop that keeps the
// entering vertex's root in a register. Correct whatever earlier vertex the not yet entered ones
// point at: a vertex's first edge relinks it. Returns the number of deaths.
template <class EdgeOf>
std::uint32_t merge_in_entry_order(std::size_t n, std::size_t m, std::uint32_t* parent, std::uint32_t* killed_at,
                                   Workspace& w, EdgeOf edge_of) {
  using Edge = Workspace::Edge;
  std::uint32_t* start = w.start.data();
  std::uint32_t sum = 0;
  for (std::size_t r = 0; r < n; ++r) {  // counts -> first slot of each group
    const std::uint32_t c = start[r];
    start[r] = sum;
    sum += c;
  }
  w.grouped.resize(std::max(w.grouped.size(), m));
  Edge* grouped = w.grouped.data();
  for (std::size_t k = 0; k < m; ++k) {
    const Edge e = edge_of(k);
    grouped[start[e.later]++] = e;
  }
  std::uint32_t current = kAlive, root = 0, deaths = 0;
  for (std::size_t e = 0; e < m; ++e) {
    const std::uint32_t r = grouped[e].later;
    const bool first = r != current;
    root = first ? r : root;  // a vertex enters as a singleton
    current = r;
    const std::uint32_t b = find_root(parent, grouped[e].earlier);
    if (b == root) continue;  // self-loop, repeated edge or cycle
    const std::uint32_t young = std::max(root, b), old = std::min(root, b);
    killed_at[young] = r;
    parent[young] = old;
    root = old;
    deaths += !first;  // a first edge only joins the vertex to a component
  }
  return deaths;
}

// Cornerpoints sorted by x only: sorts each run of equal x by y (runs are short: insertion) and
// merges equal points.
void merge_equal_births(std::vector<Cornerpoint>& pts) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < pts.size();) {
    std::size_t end = i + 1;
    while (end < pts.size() && pts[end].x == pts[i].x) ++end;
    for (std::size_t k = i + 1; k < end; ++k) {
      const Cornerpoint p = pts[k];
      std::size_t j = k;
      for (; j > i && pts[j - 1].y > p.y; --j) pts[j] = pts[j - 1];
      pts[j] = p;
    }
    for (std::size_t k = i; k < end; ++k) {
      if (k > i && pts[out - 1].y == pts[k].y)
        pts[out - 1].multiplicity = add_multiplicity(pts[out - 1].multiplicity, pts[k].multiplicity);
      else
        pts[out++] = pts[k];
    }
    i = end;
  }
  pts.resize(out);
}

// Cornerpoints (positive persistence only) in rank order of their birth, written straight into
// the result and compacted without branching on the data; the minima that never died give the
// cornerlines, sorted by x. rank_at(0..count-1) lists, in increasing order, every rank that can
// give an entry.
template <class RankAt>
void output(SizeFunction& sf, const Workspace::Entry* sorted, const std::uint32_t* killed_at,
            const std::uint32_t* parent, std::uint32_t deaths, std::size_t count, RankAt rank_at) {
  auto& points = sf.cornerpoints;
  points.resize(std::size_t{deaths} + 1);  // + 1: the slot a dropped entry is written to
  Cornerpoint* pts = points.data();
  std::size_t kept = 0;
  bool ties = false;
  double previous = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t r = rank_at(i);
    // + 0.0 turns -0.0 into +0.0, so φ values that compare equal give bit-identical output.
    const double x = sorted[r].value + 0.0, y = sorted[killed_at[r]].value + 0.0;
    pts[kept] = {x, y, 1};
    const bool keep = x < y;
    ties |= keep & (kept > 0) & (x == previous);
    previous = keep ? x : previous;
    kept += keep;
  }
  points.resize(kept);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t r = rank_at(i);
    if (parent[r] != r) continue;
    const double x = sorted[r].value + 0.0;
    if (!sf.cornerlines.empty() && sf.cornerlines.back().x == x)
      sf.cornerlines.back().multiplicity = add_multiplicity(sf.cornerlines.back().multiplicity, 1);
    else
      sf.cornerlines.push_back({x, 1});
  }
  // Equal births (ties in φ) are adjacent: sort each run by death and merge equal points.
  if (ties) merge_equal_births(points);
}

template <class EdgeAt>
SizeFunction compute(std::size_t n, std::size_t m, const std::vector<double>& phi, EdgeAt edge_at) {
  SizeFunction sf;
  if (n == 0) return sf;
  Workspace& w = workspace();

  filtration_order(phi, n, w);
  const Workspace::Entry* sorted = w.sorted.data() + 1;
  w.rank.resize(n);
  w.parent.resize(n);
  w.killed_at.resize(n);
  w.low.resize(n);
  w.start.resize(std::max(w.start.size(), n));
  std::uint32_t* rank = w.rank.data();
  std::uint32_t* parent = w.parent.data();
  std::uint32_t* killed_at = w.killed_at.data();
  std::uint32_t* low = w.low.data();
  std::uint32_t* start = w.start.data();
  // Everything below is indexed by filtration rank. killed_at[r] = r until r's component dies
  // (zero persistence otherwise); low[r] = r until an earlier neighbour of r is seen.
  for (std::uint32_t r = 0; r < n; ++r) {
    rank[sorted[r].node] = r;
    parent[r] = r;
    killed_at[r] = r;
    low[r] = r;
  }
  // Endpoints are checked after each first pass over the edges (clamped meanwhile) so that the
  // pass has no branch.
  std::uint32_t largest = 0;
  const auto clamp = static_cast<std::uint32_t>(n - 1);
  using Edge = Workspace::Edge;
  std::uint32_t deaths = 0;
  // Small graphs list their minima, the only ranks that can give an entry of the result.
  w.bucket.resize(std::max(w.bucket.size(), n));
  std::uint32_t* minimum = w.bucket.data();  // free again after filtration_order
  std::size_t minima = 0;
  if (n <= kSmallGraph) {
    // A vertex's first edge only joins it to the component of its earlier endpoint; only its
    // further edges can merge two components. So each vertex keeps one earlier neighbour, low[r]
    // (the last one listed: this pass never loads low, whose stores a load could overtake), and
    // the others are the merge candidates. A kept self-loop makes r look like a minimum; the
    // edge it displaced then kills r at once (zero persistence), as it should.
    w.edge.resize(std::max(w.edge.size(), m));
    Edge* edge = w.edge.data();
    for (std::size_t k = 0; k < m; ++k) {
      auto [u, v] = edge_at(k);
      largest = std::max(largest, std::max(u, v));
      const std::uint32_t ru = rank[std::min(u, clamp)], rv = rank[std::min(v, clamp)];
      edge[k] = {std::max(ru, rv), std::min(ru, rv)};
      low[edge[k].later] = edge[k].earlier;
    }
    check_endpoints(n, m, largest, edge_at);
    // In rank order every vertex inherits the minimum of its kept neighbour (final by then: that
    // one entered earlier); a minimum keeps itself and is listed.
    for (std::uint32_t r = 0; r < n; ++r) {
      parent[r] = parent[low[r]];
      minimum[minima] = r;
      minima += low[r] == r;
    }
    if (m + minima - n <= kFewCandidates) {  // at most that many candidates
      deaths = merge_candidates(parent, low, killed_at, edge, m);
    } else {
      std::fill(start, start + n, 0u);
      for (std::size_t k = 0; k < m; ++k) ++start[edge[k].later];
      deaths = merge_in_entry_order(n, m, parent, killed_at, w, [edge](std::size_t k) { return edge[k]; });
    }
  } else {
    // Not writing and rereading the edges: recomputing their ranks measured 30% faster at 300 nodes.
    std::fill(start, start + n, 0u);
    for (std::size_t k = 0; k < m; ++k) {
      auto [u, v] = edge_at(k);
      largest = std::max(largest, std::max(u, v));
      ++start[entry_of(rank[std::min(u, clamp)], rank[std::min(v, clamp)]).later];
    }
    check_endpoints(n, m, largest, edge_at);
    deaths = merge_in_entry_order(n, m, parent, killed_at, w, [&](std::size_t k) {
      auto [u, v] = edge_at(k);  // all < n: checked above
      return entry_of(rank[u], rank[v]);
    });
  }

  if (n <= kSmallGraph) {  // merge_in_entry_order leaves non-minima dead at zero persistence too
    output(sf, sorted, killed_at, parent, deaths, minima, [minimum](std::size_t i) { return minimum[i]; });
  } else {
    output(sf, sorted, killed_at, parent, deaths, n, [](std::size_t i) { return static_cast<std::uint32_t>(i); });
  }
  return sf;
}

// Sorts, merges and drops; entries are known to be finite with x <= y. -0.0 becomes +0.0 (adding
// +0.0 does that and nothing else): the two compare equal, so without it which sign survives a merge
// would depend on input order and equal size functions could encode to different bytes.
void canonicalize_trusted(SizeFunction& sf) {
  auto& pts = sf.cornerpoints;
  for (Cornerpoint& p : pts) {
    p.x += 0.0;
    p.y += 0.0;
  }
  for (Cornerline& l : sf.cornerlines) l.x += 0.0;
  pts.erase(
      std::remove_if(pts.begin(), pts.end(), [](const Cornerpoint& p) { return p.multiplicity == 0 || p.x == p.y; }),
      pts.end());
  std::sort(pts.begin(), pts.end(),
            [](const Cornerpoint& a, const Cornerpoint& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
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

SizeFunction size_function(std::size_t node_count, const std::vector<std::array<std::uint32_t, 2>>& edges,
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
      throw Error(context + ": cornerline " + std::to_string(i) + " is at x = " + format_double(sf.cornerlines[i].x) +
                  "; a cornerline needs a finite abscissa");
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
