// p-Wasserstein distance: exact for small diagrams (shortest augmenting paths on the sparse
// useful pairs, with a min-cost flow for diagrams that nearly coincide), Hera's auction for
// large ones.
#include <sfx/persistence/distances.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <sfx/error.hpp>

#include "persistence/auction.hpp"
#include "persistence/diagram_points.hpp"

namespace sfx {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// gain_cost's sum is trusted when at least this fraction of the largest diagonal cost (its
// weights' magnitude): its rounding, ~1e-16 of that magnitude per operation, is then a relative
// error far below 1e-12.
constexpr double kTrustedFraction = 1.0 / 64;

// One side of the problem: points expanded by multiplicity ("units"), in units of the scale.
struct Units {
  std::vector<double> x, y;
  std::vector<double> reach;  // L_q distance to the diagonal
  std::vector<double> diag;   // reach^p: the cost of sending the unit to the diagonal
  std::size_t size() const { return x.size(); }
};

struct Scratch : detail::DiagramPair {
  Units rows, cols;
  // The useful pairs of each row unit (compressed rows): those cheaper than sending both units to
  // the diagonal, with their cost c^p.
  std::vector<std::uint32_t> edge_begin, edge_col, col_begin, col_row, col_fill, candidates;
  std::vector<double> edge_cost, col_cost;
  // Flow and shortest-path state (see exact_cost).
  std::vector<int> target, source, pred, diag_pos;
  std::vector<double> pair_cost, pi, dist, u, v;
  std::vector<std::uint32_t> on_diag, frontier, settled, visited;
  std::vector<char> done;
  std::vector<Cornerline> scaled_la, scaled_lb;
};

// L_q norm of (dx, dy), factored by the larger component so that large q cannot underflow
// ((1e-2)^1000 is 0 in double) or overflow.
double ground(double dx, double dy, double q) {
  dx = std::fabs(dx);
  dy = std::fabs(dy);
  if (std::isinf(q)) return std::max(dx, dy);
  if (q == 1) return dx + dy;
  if (q == 2) return std::hypot(dx, dy);
  const double big = std::max(dx, dy), small = std::min(dx, dy);
  if (!(big > 0)) return 0;
  return big * std::pow(1 + std::pow(small / big, q), 1 / q);
}

double power(double d, double p) { return p == 1 ? d : (p == 2 ? d * d : std::pow(d, p)); }
double root(double d, double p) { return p == 1 ? d : (p == 2 ? std::sqrt(d) : std::pow(d, 1 / p)); }

void expand(const detail::PointSet& s, double scale, double p, double diag_factor, Units& out) {
  out.x.clear();
  out.y.clear();
  out.reach.clear();
  out.diag.clear();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double x = s.x[i] / scale, y = s.y[i] / scale, reach = s.half[i] / scale * diag_factor;
    for (std::uint32_t k = 0; k < s.mult[i]; ++k) {
      out.x.push_back(x);
      out.y.push_back(y);
      out.reach.push_back(reach);
      out.diag.push_back(power(reach, p));
    }
  }
}

// The useful pairs (c^p < diag(a_i) + diag(b_j)) of each row unit, with their costs.
void build_edges(Scratch& s, double p, double q) {
  const Units& R = s.rows;
  const Units& C = s.cols;
  const std::size_t n = R.size(), m = C.size();
  s.edge_begin.assign(n + 1, 0);
  s.edge_col.clear();
  s.edge_cost.clear();
  s.candidates.resize(m);
  const double* cx = C.x.data();
  const double* cy = C.y.data();
  const double* creach = C.reach.data();
  std::uint32_t* cand = s.candidates.data();
  const bool max_norm = std::isinf(q);
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = R.x[i], yi = R.y[i], ri = R.reach[i], di = R.diag[i];
    // c >= max(|dx|, |dy|) under every L_q, and c < reach_i + reach_j is necessary for
    // c^p < reach_i^p + reach_j^p (p >= 1): a cheap test first, without branches (about one
    // pair in ten passes it, unpredictably).
    std::size_t count = 0;
    for (std::size_t j = 0; j < m; ++j) {
      cand[count] = static_cast<std::uint32_t>(j);
      count += std::max(std::fabs(xi - cx[j]), std::fabs(yi - cy[j])) < ri + creach[j];
    }
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t j = cand[k];
      const double dx = std::fabs(xi - cx[j]), dy = std::fabs(yi - cy[j]);
      const double c = power(max_norm ? std::max(dx, dy) : ground(dx, dy, q), p);
      if (c < di + C.diag[j]) {
        s.edge_col.push_back(static_cast<std::uint32_t>(j));
        s.edge_cost.push_back(c);
      }
    }
    s.edge_begin[i + 1] = static_cast<std::uint32_t>(s.edge_col.size());
  }
}

// Minimum over partial matchings M of Σ_M c^p + Σ_unmatched diag, exactly: a min-cost
// transportation problem on n + m + 2 nodes. Each row unit a_i supplies 1 and each column unit
// b_j demands 1; the diagonal is two nodes, D_A (demand n: where row units go, a_i -> D_A at
// diag(a_i)) and D_B (supply m: where column units come from, D_B -> b_j at diag(b_j)), joined by
// D_B -> D_A at cost 0 and unbounded capacity. This is the classical augmented (n + m)-square
// assignment with its n·m block of free diagonal-to-diagonal pairs folded into one edge.
// Only pairs with c^p < diag(a_i) + diag(b_j) are edges (any other one can be swapped for two
// diagonals and a unit on D_B -> D_A at no extra cost); for size functions, whose points are
// mostly near the diagonal, they are few.
//
// Successive shortest paths with potentials (Dijkstra on reduced costs cost + pi(x) - pi(y) >= 0,
// stopped at the first end reached); every augmentation along a shortest path keeps the flow
// optimal for the supplies and demands met so far, so the final flow is optimal.
//  1. Each row unit, searching forward: to a free column, or to D_A, which cannot fill yet (the
//     searches stay small: a row's diagonal ends them).
//  2. D_B -> D_A carries as many units as D_A still needs (one augmentation: at reduced cost 0
//     it is a shortest path, potentials untouched).
//  3. Each column unit still unfed, searching backward to D_B (again small: the column's own
//     diagonal D_B -> b_j ends them).
// Costs enter the searches as they are (no differences of large diagonal costs), so the result
// keeps the relative precision of the costs it sums, also when the diagrams nearly coincide.
double flow_cost(Scratch& s, double p, double q) {
  constexpr int kNone = -1, kDiag = -2;
  const Units& R = s.rows;
  const Units& C = s.cols;
  const std::size_t n = R.size(), m = C.size();
  const std::size_t node_da = n + m, node_db = n + m + 1, nodes = n + m + 2;

  // The edges by column (for the backward searches).
  s.col_begin.assign(m + 1, 0);
  for (const std::uint32_t j : s.edge_col) ++s.col_begin[j + 1];
  for (std::size_t j = 0; j < m; ++j) s.col_begin[j + 1] += s.col_begin[j];
  s.col_row.resize(s.edge_col.size());
  s.col_cost.resize(s.edge_col.size());
  s.col_fill.assign(s.col_begin.begin(), s.col_begin.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t e = s.edge_begin[i]; e < s.edge_begin[i + 1]; ++e) {
      const std::uint32_t k = s.col_fill[s.edge_col[e]]++;
      s.col_row[k] = static_cast<std::uint32_t>(i);
      s.col_cost[k] = s.edge_cost[e];
    }

  // target[i]: the column of row unit i, kDiag or kNone; source[j]: the row of column unit j,
  // kDiag (fed by D_B) or kNone. on_diag lists the rows sent to D_A (diag_pos: their index).
  s.target.assign(n, kNone);
  s.pair_cost.assign(n, 0);
  s.source.assign(m, kNone);
  s.diag_pos.assign(n, kNone);
  s.on_diag.clear();
  s.pi.assign(nodes, 0);
  s.dist.assign(nodes, kInf);
  s.pred.assign(nodes, kNone);
  s.done.assign(nodes, 0);
  std::size_t flow_ba = 0;  // units on D_B -> D_A

  auto relax = [&](std::size_t y, double d, std::size_t from) {
    if (s.done[y] || !(d < s.dist[y])) return;
    if (s.dist[y] == kInf) s.frontier.push_back(static_cast<std::uint32_t>(y));
    s.dist[y] = d;
    s.pred[y] = static_cast<int>(from);
  };
  // Settles the nearest node of the frontier (an end wins ties: it stops the search).
  auto settle = [&](auto is_end) {
    std::size_t pick = 0;
    for (std::size_t k = 1; k < s.frontier.size(); ++k) {
      const double dk = s.dist[s.frontier[k]], dp = s.dist[s.frontier[pick]];
      if (dk < dp || (dk == dp && is_end(s.frontier[k]))) pick = k;
    }
    const std::size_t x = s.frontier[pick];
    s.frontier[pick] = s.frontier.back();
    s.frontier.pop_back();
    s.done[x] = 1;
    s.settled.push_back(static_cast<std::uint32_t>(x));
    return x;
  };
  auto start = [&](std::size_t x) {
    s.frontier.clear();
    s.settled.clear();
    s.dist[x] = 0;
    s.frontier.push_back(static_cast<std::uint32_t>(x));
  };
  auto reset = [&] {
    for (const std::uint32_t x : s.frontier) s.dist[x] = kInf;
    for (const std::uint32_t x : s.settled) {
      s.dist[x] = kInf;
      s.done[x] = 0;
    }
  };
  // One unit more on the residual edge x -> y (a forward edge, or the reverse of one: cancels
  // its flow). Updates commute along a path: a node's new partner is set by its forward edge.
  auto push = [&](std::size_t x, std::size_t y) {
    if (x < n && y < n + m) {  // a_x -> b_j
      const std::size_t j = y - n;
      s.target[x] = static_cast<int>(j);
      s.source[j] = static_cast<int>(x);
      s.pair_cost[x] = power(ground(R.x[x] - C.x[j], R.y[x] - C.y[j], q), p);
    } else if (x < n) {  // a_x -> D_A
      s.target[x] = kDiag;
      s.diag_pos[x] = static_cast<int>(s.on_diag.size());
      s.on_diag.push_back(static_cast<std::uint32_t>(x));
    } else if (x == node_da && y < n) {  // cancels a_y -> D_A
      const auto k = static_cast<std::size_t>(s.diag_pos[y]);
      s.on_diag[k] = s.on_diag.back();
      s.diag_pos[s.on_diag[k]] = static_cast<int>(k);
      s.on_diag.pop_back();
      s.diag_pos[y] = kNone;
    } else if (x == node_db && y < n + m) {  // D_B -> b_j
      s.source[y - n] = kDiag;
    } else if (x == node_db) {  // D_B -> D_A
      ++flow_ba;
    } else if (x == node_da) {  // cancels D_B -> D_A
      --flow_ba;
    }
    // b_j -> a_i and b_j -> D_B cancel flow whose replacement the path sets.
  };
  auto no_path = [] {
    return Error("wasserstein_distance: internal error, no augmenting path (please report this input)");
  };

  // 1. Row units, forward. D_A cannot fill (n row units at most reach it), so no search goes
  //    past it, and D_B (no flow yet) is unreachable.
  for (std::size_t root = 0; root < n; ++root) {
    start(root);
    auto is_end = [&](std::size_t x) { return x == node_da || (x >= n && x < n + m && s.source[x - n] == kNone); };
    std::size_t end = nodes;
    while (!s.frontier.empty()) {
      const std::size_t x = settle(is_end);
      if (is_end(x)) {
        end = x;
        break;
      }
      const double dx = s.dist[x] + s.pi[x];
      if (x < n) {
        for (std::uint32_t e = s.edge_begin[x]; e < s.edge_begin[x + 1]; ++e) {
          const std::size_t j = s.edge_col[e];
          if (s.target[x] != static_cast<int>(j)) relax(n + j, dx + s.edge_cost[e] - s.pi[n + j], x);
        }
        if (s.target[x] != kDiag) relax(node_da, dx + R.diag[x] - s.pi[node_da], x);
      } else {  // b_j, fed by a row unit: back along that flow
        const auto i = static_cast<std::size_t>(s.source[x - n]);
        relax(i, dx - s.pair_cost[i] - s.pi[i], x);
      }
    }
    if (end == nodes) throw no_path();
    const double reach = s.dist[end];
    for (const std::uint32_t x : s.settled) s.pi[x] += s.dist[x] - reach;
    for (std::size_t y = end; y != root;) {
      const auto x = static_cast<std::size_t>(s.pred[y]);
      push(x, y);
      y = x;
    }
    reset();
  }

  // 2. D_B -> D_A: the units D_A still needs (one per row unit on a column, at most m).
  flow_ba = n - s.on_diag.size();

  // 3. Unfed column units, backward: dist is the reduced length of a path from the node to the
  //    root, whose end is D_B; pred points along the path towards the root.
  for (std::size_t root = n; root < n + m; ++root) {
    if (s.source[root - n] != kNone) continue;
    start(root);
    auto is_end = [&](std::size_t x) { return x == node_db; };
    bool found = false;
    while (!s.frontier.empty()) {
      const std::size_t y = settle(is_end);
      if (y == node_db) {
        found = true;
        break;
      }
      const double dy = s.dist[y] - s.pi[y];  // reduced cost of x -> y: cost + pi[x] - pi[y]
      if (y >= n && y < n + m) {              // into b_l: from row units not on it, from D_B if not fed by it
        const std::size_t l = y - n;
        for (std::uint32_t k = s.col_begin[l]; k < s.col_begin[l + 1]; ++k) {
          const std::size_t i = s.col_row[k];
          if (s.target[i] != static_cast<int>(l)) relax(i, dy + s.col_cost[k] + s.pi[i], y);
        }
        if (s.source[l] != kDiag) relax(node_db, dy + C.diag[l] + s.pi[node_db], y);
      } else if (y < n) {  // into a_i: the reverse of its flow
        if (s.target[y] >= 0) {
          const std::size_t l = static_cast<std::size_t>(s.target[y]);
          relax(n + l, dy - s.pair_cost[y] + s.pi[n + l], y);
        } else {
          relax(node_da, dy - R.diag[y] + s.pi[node_da], y);
        }
      } else {
        // Into D_A. pi(D_A) == pi(D_B) throughout (both 0 after step 2; whenever a search
        // settles D_A it settles D_B next at the same distance), so D_B -> D_A has reduced cost
        // 0: D_B is next and ends the search, and D_A's other edges need no relaxing.
        relax(node_db, s.dist[y], y);
      }
    }
    if (!found) throw no_path();
    const double reach = s.dist[node_db];
    for (const std::uint32_t x : s.settled) s.pi[x] += reach - s.dist[x];
    for (std::size_t x = node_db; x != root;) {
      const auto y = static_cast<std::size_t>(s.pred[x]);
      push(x, y);
      x = y;
    }
    reset();
  }

  double total = 0;
  for (std::size_t i = 0; i < n; ++i) total += s.target[i] >= 0 ? s.pair_cost[i] : R.diag[i];
  for (std::size_t j = 0; j < m; ++j)
    if (s.source[j] == kDiag) total += C.diag[j];
  return total;
}

// The same minimum, fast: Σ diag + min Σ_M w with w = c^p − diag(a) − diag(b) < 0 on the edges.
// Each row unit is assigned to a column or to its own diagonal (a private column of weight 0,
// reachable only from that row: a leaf of the search, tried when the row is reached), one row
// at a time by a shortest augmenting path (Dijkstra on reduced weights w − u − v >= 0, as in the
// Jonker–Volgenant / Crouse rectangular assignment algorithm). The sum is recomputed from the
// matching with nonnegative terms only. The weights are differences of diagonal costs, so the
// matching is only as good as their absolute rounding, about 1e-16 of the largest diagonal
// cost: exact_cost checks that the sum is far above that.
double gain_cost(Scratch& s, double p, double q) {
  constexpr int kFree = -1, kDiag = -2;
  const Units& R = s.rows;
  const Units& C = s.cols;
  const std::size_t n = R.size(), m = C.size();
  s.u.assign(n, 0);
  s.v.assign(m, 0);
  s.dist.assign(m, kInf);
  s.pred.assign(m, kFree);
  s.done.assign(m, 0);
  s.target.assign(n, kFree);
  s.source.assign(m, kFree);
  for (std::size_t root = 0; root < n; ++root) {
    if (s.edge_begin[root] == s.edge_begin[root + 1]) {
      s.target[root] = kDiag;  // no useful edge: u stays 0, tight on its diagonal
      continue;
    }
    s.visited.clear();
    s.settled.clear();
    s.frontier.clear();
    double level = 0;  // distance of the row being scanned
    double best_diag = kInf;
    int best_diag_row = kFree, sink_col = kFree;
    std::size_t i = root;
    for (;;) {
      s.visited.push_back(static_cast<std::uint32_t>(i));
      const double base = level - s.u[i];
      if (base < best_diag) {  // the row's own diagonal: weight 0, potential 0
        best_diag = base;
        best_diag_row = static_cast<int>(i);
      }
      const double di = R.diag[i];
      for (std::uint32_t e = s.edge_begin[i]; e < s.edge_begin[i + 1]; ++e) {
        const std::uint32_t j = s.edge_col[e];
        if (s.done[j]) continue;
        const double r = base + (s.edge_cost[e] - di - C.diag[j]) - s.v[j];
        if (r < s.dist[j]) {
          if (s.dist[j] == kInf) s.frontier.push_back(j);
          s.dist[j] = r;
          s.pred[j] = static_cast<int>(i);
        }
      }
      // The nearest unsettled column; a free one wins ties (it ends the search).
      std::size_t pick = 0;
      double lowest = kInf;
      for (std::size_t k = 0; k < s.frontier.size(); ++k) {
        const std::uint32_t j = s.frontier[k];
        const double d = s.dist[j];
        if (d < lowest || (d == lowest && s.source[j] == kFree)) {
          lowest = d;
          pick = k;
        }
      }
      if (best_diag <= lowest) {  // a diagonal is free: it ends the search
        level = best_diag;
        break;
      }
      const std::uint32_t j = s.frontier[pick];
      s.frontier[pick] = s.frontier.back();
      s.frontier.pop_back();
      s.done[j] = 1;
      s.settled.push_back(j);
      level = lowest;
      if (s.source[j] == kFree) {
        sink_col = static_cast<int>(j);
        break;
      }
      i = static_cast<std::size_t>(s.source[j]);
    }
    // Potentials: keep matched edges tight and all reduced weights nonnegative.
    s.u[root] += level;
    for (std::size_t k = 1; k < s.visited.size(); ++k) {
      const std::uint32_t r = s.visited[k];
      s.u[r] += level - s.dist[static_cast<std::size_t>(s.target[r])];
    }
    for (const std::uint32_t j : s.settled) s.v[j] -= level - s.dist[j];
    // Augment along the path back to the root.
    int col = kDiag;
    std::size_t row = static_cast<std::size_t>(best_diag_row);
    if (sink_col != kFree) {
      col = sink_col;
      row = static_cast<std::size_t>(s.pred[static_cast<std::size_t>(col)]);
    }
    for (;;) {
      if (col >= 0) s.source[static_cast<std::size_t>(col)] = static_cast<int>(row);
      std::swap(s.target[row], col);
      if (row == root) break;
      row = static_cast<std::size_t>(s.pred[static_cast<std::size_t>(col)]);
    }
    for (const std::uint32_t j : s.frontier) s.dist[j] = kInf;
    for (const std::uint32_t j : s.settled) {
      s.dist[j] = kInf;
      s.done[j] = 0;
    }
  }
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int j = s.target[i];
    total +=
        j >= 0
            ? power(ground(R.x[i] - C.x[static_cast<std::size_t>(j)], R.y[i] - C.y[static_cast<std::size_t>(j)], q), p)
            : R.diag[i];
  }
  for (std::size_t j = 0; j < m; ++j)
    if (s.source[j] == kFree) total += C.diag[j];
  return total;
}

// The exact minimum: gain_cost when its sum is far above the rounding of its weights (a
// relative error below ~1e-14 then), otherwise (diagrams much closer to each other than to the
// diagonal) flow_cost, whose searches compare costs, not differences of diagonal costs.
double exact_cost(Scratch& s, double p, double q) {
  build_edges(s, p, q);
  double largest = 0;
  for (const Units* side : {&s.rows, &s.cols})
    for (const double d : side->diag) largest = std::max(largest, d);
  const double fast = gain_cost(s, p, q);
  if (fast >= kTrustedFraction * largest) return fast;
  return flow_cost(s, p, q);
}

// Σ c^p + Σ |line − line'|^p of an optimal matching, in units of `scale`.
double exact_in_units(Scratch& s, double scale, double p, double q, double diag_factor) {
  // The side with more units gives the rows, so that W(a, b) and W(b, a) sum the same terms in
  // the same order.
  std::uint64_t units_a = 0, units_b = 0;
  for (const auto k : s.a.mult) units_a += k;
  for (const auto k : s.b.mult) units_b += k;
  const bool swap = units_b > units_a;
  expand(swap ? s.b : s.a, scale, p, diag_factor, s.rows);
  expand(swap ? s.a : s.b, scale, p, diag_factor, s.cols);
  double finite = 0;
  if (s.rows.size() == 0 || s.cols.size() == 0) {
    for (const Units* side : {&s.rows, &s.cols})
      for (const double d : side->diag) finite += d;
  } else {
    finite = exact_cost(s, p, q);
  }
  s.scaled_la = s.la;  // no allocation once grown
  s.scaled_lb = s.lb;
  for (auto* lines : {&s.scaled_la, &s.scaled_lb})
    for (Cornerline& l : *lines) l.x /= scale;
  return finite + detail::line_matching_cost(s.scaled_la, s.scaled_lb, p);
}

double power_of_two_above(double x) {
  int e = 0;
  std::frexp(x, &e);  // x = f · 2^e, 0.5 <= f < 1
  return std::ldexp(1.0, e);
}

std::string show(double v) { return std::to_string(v); }

// Not inlined, so that callers keep a plain reference (see size_function.cpp).
[[gnu::noinline]] Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

double wasserstein_distance(const SizeFunction& a, const SizeFunction& b, double p, const WassersteinOptions& options) {
  if (!(p >= 1) || !(p <= kMaxWassersteinP))
    throw Error("wasserstein_distance: p = " + show(p) + ", expected 1 <= p <= " + show(kMaxWassersteinP) +
                " (W_p approaches the matching distance, its p = inf limit, long before)");
  const double q = options.internal_p;
  if (!(q >= 1)) throw Error("wasserstein_distance: internal_p = " + show(q) + ", expected q >= 1 or +inf (max-norm)");
  if (!(options.auction_relative_error > 0)) throw Error("wasserstein_distance: auction_relative_error must be > 0");

  Scratch& s = scratch();
  detail::load_pair(a, b, "wasserstein_distance", s);  // validates both
  // The L_q distance from (x, y) to the diagonal is ((y − x)/2)·2^(1/q).
  const double diag_factor = std::isinf(q) ? 1.0 : std::pow(2.0, 1 / q);
  std::uint64_t units = 0;
  for (auto mlt : s.a.mult) units += mlt;
  for (auto mlt : s.b.mult) units += mlt;

  if (units <= options.exact_limit) {
    // Scale: the power of two just above the largest diagonal or cornerline cost (a power of two
    // divides exactly, so the result is that of the unscaled sum whenever that one is finite).
    // It bounds the matching distance from above, so no term of an optimal matching exceeds
    // 2^(p + p/q) in these units (no overflow; pairs dearer than both diagonals are never formed).
    const double line_gap = detail::line_matching_cost(s.la, s.lb, -1);
    if (std::isinf(line_gap)) return line_gap;  // unequal numbers of cornerlines
    double largest = line_gap;
    for (const auto* set : {&s.a, &s.b})
      for (const double h : set->half) largest = std::max(largest, h * diag_factor);
    if (!(largest > 0)) return 0;  // nothing off the diagonal, the same cornerlines
    double scale = power_of_two_above(largest);
    double total = exact_in_units(s, scale, p, q, diag_factor);
    // A sum far below 1 may have lost terms to underflow (p large, the diagrams close compared
    // with their persistence): redo it in units of (the power of two above) the matching
    // distance S, in which every matching costs at least 2^-p (its largest term is at least S
    // under any L_q, q >= 1).
    if (!(total >= 1e-200)) {
      const double bottleneck = matching_distance(a, b);
      if (!(bottleneck > 0)) return 0;  // a perfect matching of zero costs under every L_q
      scale = power_of_two_above(bottleneck);
      total = exact_in_units(s, scale, p, q, diag_factor);
    }
    return scale * root(total, p);
  }

  // Large diagrams: Hera's auction, in units of the matching distance S (every matching costs
  // at least 1 in these units, and the bottleneck-optimal one at most (units) * 2^(p/q)).
  const double scale = matching_distance(a, b);  // +inf for unequal numbers of cornerlines
  if (std::isinf(scale)) return scale;
  if (!(scale > 0)) return 0;
  for (detail::PointSet* set : {&s.a, &s.b})
    for (std::size_t i = 0; i < set->size(); ++i) {
      set->x[i] /= scale;
      set->y[i] /= scale;
      set->half[i] /= scale;
    }
  for (auto* lines : {&s.la, &s.lb})
    for (Cornerline& l : *lines) l.x /= scale;
  const double lines = detail::line_matching_cost(s.la, s.lb, p);
  // Hera computes its own costs^p; they stay finite while the largest possible cost does.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto* set : {&s.a, &s.b})
    for (std::size_t i = 0; i < set->size(); ++i) {
      lo = std::min({lo, set->x[i], set->y[i]});
      hi = std::max({hi, set->x[i], set->y[i]});
    }
  if (!std::isfinite(power(2 * (hi - lo), p)))
    throw Error("wasserstein_distance: p = " + show(p) + " is too large for these " + std::to_string(units) +
                " cornerpoints: the auction's costs^p would overflow; use a smaller p, a larger exact_limit, or "
                "the matching distance");
  const double finite = detail::auction_wasserstein_cost(s.a, s.b, p, q, options.auction_relative_error);
  return scale * std::pow(finite + lines, 1 / p);
}

}  // namespace sfx
