// The size function of a size graph (G, φ) as its formal series (paper §3, §5): cornerpoints
// (x, y), x < y, with multiplicity, and cornerlines x = a (one per connected component).
// This is the 0-dimensional persistence diagram of the lower-star filtration of φ.
#pragma once

#include <cstdint>
#include <vector>

namespace sfx {

struct Cornerpoint {
  double x = 0;  // birth: φ of the younger component's minimum
  double y = 0;  // death: φ at which it merges into an older one
  std::uint32_t multiplicity = 1;

  bool operator==(const Cornerpoint& o) const { return x == o.x && y == o.y && multiplicity == o.multiplicity; }
};

struct Cornerline {
  double x = 0;  // φ of the minimum of a connected component (never dies)
  std::uint32_t multiplicity = 1;

  bool operator==(const Cornerline& o) const { return x == o.x && multiplicity == o.multiplicity; }
};

// Canonical form: cornerpoints sorted by (x, y), cornerlines by x, equal entries merged
// into one with multiplicity, zero-persistence points dropped.
struct SizeFunction {
  std::vector<Cornerpoint> cornerpoints;
  std::vector<Cornerline> cornerlines;

  bool operator==(const SizeFunction& o) const {
    return cornerpoints == o.cornerpoints && cornerlines == o.cornerlines;
  }
  bool empty() const { return cornerpoints.empty() && cornerlines.empty(); }
};

}  // namespace sfx
