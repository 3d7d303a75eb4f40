// Internal: disjoint sets over 0..n-1 (components of meshes, soups and boundary graphs).
#pragma once

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <utility>
#include <vector>

namespace sfx::detail {

// Path halving; a union keeps the smaller root, so every root is its set's smallest member and
// roots (hence anything keyed or ordered by them) do not depend on the order of the unions.
class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::size_t(0)); }

  std::size_t find(std::size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  // Joins the sets of a and b; returns {kept root, absorbed root} (equal when already joined).
  std::pair<std::size_t, std::size_t> unite(std::size_t a, std::size_t b) {
    const std::size_t ra = find(a), rb = find(b);
    const std::size_t keep = std::min(ra, rb), gone = std::max(ra, rb);
    parent_[gone] = keep;
    return {keep, gone};
  }
  bool is_root(std::size_t x) const { return parent_[x] == x; }
  std::size_t size() const { return parent_.size(); }

 private:
  std::vector<std::size_t> parent_;
};

}  // namespace sfx::detail
