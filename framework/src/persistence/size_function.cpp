#include <sfx/persistence.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include <sfx/error.hpp>

namespace sfx {

namespace {

std::string format_double(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

void check_phi(std::size_t node_count, const std::vector<double>& phi) {
  if (phi.size() != node_count)
    throw Error("size_function: the measuring function gave " + std::to_string(phi.size()) +
                " values for a graph of " + std::to_string(node_count) +
                " nodes; it must give exactly one value per node");
  if (node_count > std::numeric_limits<std::uint32_t>::max())
    throw Error("size_function: " + std::to_string(node_count) +
                " nodes is more than the 2^32-1 node ids can address");
  for (std::size_t i = 0; i < phi.size(); ++i)
    if (!std::isfinite(phi[i]))
      throw Error("size_function: φ(node " + std::to_string(i) + ") = " + format_double(phi[i]) +
                  "; measuring functions must return finite values");
}

std::uint32_t add_multiplicity(std::uint32_t a, std::uint32_t b) {
  if (a > std::numeric_limits<std::uint32_t>::max() - b)
    throw Error("size function: merged multiplicity exceeds 2^32-1");
  return a + b;
}

// Union-find over filtration ranks; each root remembers the oldest rank (its minimum) of its
// component, which survives a merge (elder rule).
template <class EdgeAt>
SizeFunction compute(std::size_t n, std::size_t m, const std::vector<double>& phi, EdgeAt edge_at) {
  SizeFunction sf;
  if (n == 0) return sf;

  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return phi[a] < phi[b] || (phi[a] == phi[b] && a < b);
  });
  std::vector<std::uint32_t> rank(n);
  for (std::uint32_t r = 0; r < n; ++r) rank[order[r]] = r;

  // Counting sort of the edges by the rank at which they enter (the later endpoint); we keep
  // only the earlier endpoint's rank: the later one is the bucket itself.
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::size_t k = 0; k < m; ++k) {
    auto [u, v] = edge_at(k);
    if (u >= n || v >= n)
      throw Error("size_function: edge " + std::to_string(k) + " joins nodes " + std::to_string(u) +
                  " and " + std::to_string(v) + ", but the graph has only " + std::to_string(n) +
                  " nodes (ids 0.." + std::to_string(n - 1) + ")");
    ++start[std::max(rank[u], rank[v]) + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> earlier(m);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < m; ++k) {
      auto [u, v] = edge_at(k);
      std::uint32_t ru = rank[u], rv = rank[v];
      earlier[fill[std::max(ru, rv)]++] = std::min(ru, rv);
    }
  }

  std::vector<std::uint32_t> parent(n), size(n, 1), oldest(n);
  std::iota(parent.begin(), parent.end(), 0u);
  std::iota(oldest.begin(), oldest.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };

  std::vector<Cornerpoint>& points = sf.cornerpoints;
  for (std::uint32_t r = 0; r < n; ++r) {
    const double death = phi[order[r]];
    for (std::uint32_t e = start[r]; e < start[r + 1]; ++e) {
      std::uint32_t a = find(r), b = find(earlier[e]);
      if (a == b) continue;  // self-loop, repeated edge or cycle
      const std::uint32_t young = std::max(oldest[a], oldest[b]);
      const std::uint32_t old = std::min(oldest[a], oldest[b]);
      const double birth = phi[order[young]];
      if (birth < death) points.push_back({birth, death, 1});
      if (size[a] < size[b]) std::swap(a, b);
      parent[b] = a;
      size[a] += size[b];
      oldest[a] = old;
    }
  }
  for (std::uint32_t r = 0; r < n; ++r)
    if (parent[r] == r) sf.cornerlines.push_back({phi[order[oldest[r]]], 1});

  canonicalize(sf);
  return sf;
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
  std::sort(lines.begin(), lines.end(), [](const Cornerline& a, const Cornerline& b) { return a.x < b.x; });
  out = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (out > 0 && lines[out - 1].x == lines[i].x)
      lines[out - 1].multiplicity = add_multiplicity(lines[out - 1].multiplicity, lines[i].multiplicity);
    else
      lines[out++] = lines[i];
  }
  lines.resize(out);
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
