// Size functions of size graphs (paper §3 and §5): the formal series of cornerpoints and
// cornerlines of (G, φ), computed with union-find and the elder rule.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <sfx/size_function.hpp>
#include <sfx/skeletal_graph.hpp>

namespace sfx {

// The size function of the size graph (G, φ), G given by its node count and edge list.
//
// Vertex filtration: nodes enter in increasing φ (ties broken by node index), an edge enters
// with the later of its endpoints (at the max of their φ values). When an edge joins two
// components, the younger one (later minimum) dies: a cornerpoint (φ(its minimum), φ(edge)).
// Zero-persistence points are dropped; every connected component left gives one cornerline at
// φ of its minimum. Self-loops and repeated edges are allowed (they change nothing).
// O(n log n + m log n) (a bucket sort of φ, linear for spread-out values; only the edges that
// can merge two components, or on larger graphs all of them, ordered by entry; union-find
// linking the later minimum under the earlier, with path halving). The result is canonical
// (see size_function.hpp).
// Thread-safe (per-thread scratch buffers).
//
// Throws sfx::Error if phi.size() != node_count, a φ value is NaN or infinite, or an edge
// names a node >= node_count.
SizeFunction size_function(std::size_t node_count, const std::vector<std::array<std::uint32_t, 2>>& edges,
                           const std::vector<double>& phi);

// Same, for the skeletal graph: nodes are its regions, edges its arcs (lower, upper).
SizeFunction size_function(const SkeletalGraph& graph, const std::vector<double>& phi);

// Brings a size function into canonical form: cornerpoints sorted by (x, y), cornerlines by x,
// equal entries merged (multiplicities added), zero-persistence points (x == y) and entries of
// multiplicity 0 dropped. Throws sfx::Error on an invalid entry (see validate_size_function).
void canonicalize(SizeFunction& sf);

// Checks that every entry is meaningful: cornerpoints have finite x < y or x == y (a point on
// the diagonal, which counts for nothing), cornerlines a finite x. Multiplicity 0 is accepted
// (the entry counts for nothing). Throws sfx::Error naming `context`, the entry and its values.
void validate_size_function(const SizeFunction& sf, const std::string& context);

// Number of cornerpoints / cornerlines counted with multiplicity.
std::size_t cornerpoint_count(const SizeFunction& sf);
std::size_t cornerline_count(const SizeFunction& sf);

}  // namespace sfx
