// Zero-area cap removal by edge flips (lossless: a cap's middle vertex lies on the flipped edge).
#include <algorithm>
#include <cstdint>
#include <unordered_map>

#include <sfx/mesh/mesh_io.hpp>

#include "readers.hpp"

namespace sfx {
namespace {

// Same criterion as validation: twice the area below 1e-12 of the longest edge squared.
bool zero_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double longest = std::max({distance(a, b), distance(b, c), distance(c, a)});
  return !(norm(cross(b - a, c - a)) > 1e-12 * longest * longest);
}

std::uint64_t key(VertexId a, VertexId b) { return std::uint64_t(a) << 32 | b; }

}  // namespace

std::size_t flip_zero_area_caps(TriangleMesh& mesh) {
  std::vector<Vec3> scaled;  // judged at unit scale, like validation
  const auto& v = detail::at_unit_scale(mesh.vertices, scaled);
  auto& tris = mesh.triangles;
  auto degenerate = [&](const Triangle& t) { return zero_area(v[t[0]], v[t[1]], v[t[2]]); };
  std::vector<std::uint32_t> todo;
  for (std::uint32_t f = 0; f < tris.size(); ++f)
    if (degenerate(tris[f])) todo.push_back(f);
  if (todo.empty()) return 0;

  // Directed edge -> face, kept up to date through the flips.
  std::unordered_map<std::uint64_t, std::uint32_t> edge_face;
  edge_face.reserve(3 * tris.size());
  for (std::uint32_t f = 0; f < tris.size(); ++f)
    for (int k = 0; k < 3; ++k) edge_face[key(tris[f][k], tris[f][(k + 1) % 3])] = f;
  auto set_face = [&](std::uint32_t f, const Triangle& t) {
    for (int k = 0; k < 3; ++k) edge_face.erase(key(tris[f][k], tris[f][(k + 1) % 3]));
    tris[f] = t;
    for (int k = 0; k < 3; ++k) edge_face[key(t[k], t[(k + 1) % 3])] = f;
  };

  std::size_t flips = 0;
  // A flip can only make a neighbour flippable, so a few sweeps reach the fixed point.
  for (int sweep = 0; sweep < 4 && !todo.empty(); ++sweep) {
    std::vector<std::uint32_t> left;
    for (std::uint32_t f : todo) {
      const Triangle t = tris[f];
      if (!degenerate(t)) continue;
      // Rotate so that p->q is the longest edge and m the vertex opposite to it.
      int k = 0;
      double best = -1;
      for (int i = 0; i < 3; ++i) {
        const double len = distance(v[t[i]], v[t[(i + 1) % 3]]);
        if (len > best) best = len, k = i;
      }
      const VertexId p = t[k], q = t[(k + 1) % 3], m = t[(k + 2) % 3];
      const auto across = edge_face.find(key(q, p));
      if (across == edge_face.end()) {
        left.push_back(f);
        continue;
      }
      const std::uint32_t g = across->second;
      const Triangle& u = tris[g];
      VertexId r = u[0];
      for (VertexId w : u)
        if (w != p && w != q) r = w;
      // Quad q, m, p, r: the new diagonal m-r must be new, and both new triangles proper.
      const Triangle a{m, p, r}, b{r, q, m};
      if (r == m || edge_face.count(key(m, r)) || edge_face.count(key(r, m)) || degenerate(a) || degenerate(b)) {
        left.push_back(f);
        continue;
      }
      set_face(f, a);
      set_face(g, b);
      ++flips;
    }
    if (left.size() == todo.size()) break;
    todo.swap(left);
  }
  return flips;
}

}  // namespace sfx
