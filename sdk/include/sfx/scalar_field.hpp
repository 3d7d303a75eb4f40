// A real function on the mesh vertices, linearly interpolated over triangles (paper's f).
#pragma once

#include <vector>

namespace sfx {

// values[v] = f(vertex v). Size equals the mesh's vertex count; every value finite.
struct ScalarField {
  std::vector<double> values;

  std::size_t size() const { return values.size(); }
  double operator[](std::size_t v) const { return values[v]; }
};

}  // namespace sfx
