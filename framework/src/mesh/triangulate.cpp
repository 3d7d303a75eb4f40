// Polygon triangulation by ear clipping in the polygon's best-fit plane, and normalization.
#include <algorithm>
#include <cmath>
#include <string>

#include <sfx/error.hpp>
#include <sfx/geometry/bounding.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "readers.hpp"

namespace sfx {
namespace {

// Beyond this many corners ear clipping (cubic in the worst case) gives way to a fan.
constexpr std::size_t kMaxEarClipping = 1024;

struct P2 {
  double u, v;
};

double cross2(const P2& o, const P2& a, const P2& b) { return (a.u - o.u) * (b.v - o.v) - (a.v - o.v) * (b.u - o.u); }

bool inside_or_on(const P2& p, const P2& a, const P2& b, const P2& c, double orient) {
  return orient * cross2(a, b, p) >= 0 && orient * cross2(b, c, p) >= 0 && orient * cross2(c, a, p) >= 0;
}

void ear_clip(const std::vector<Vec3>& vertices, const std::vector<VertexId>& face, std::vector<Triangle>& out) {
  const std::size_t k = face.size();
  auto fan = [&](const std::vector<std::size_t>& ring) {
    for (std::size_t i = 1; i + 1 < ring.size(); ++i) out.push_back({face[ring[0]], face[ring[i]], face[ring[i + 1]]});
  };
  std::vector<std::size_t> ring(k);
  for (std::size_t i = 0; i < k; ++i) ring[i] = i;
  if (k > kMaxEarClipping) return fan(ring);

  // Project along the dominant axis of the Newell normal.
  Vec3 n;
  for (std::size_t i = 0; i < k; ++i) n += cross(vertices[face[i]], vertices[face[(i + 1) % k]]);
  const double ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
  const int drop = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
  std::vector<P2> p(k);
  for (std::size_t i = 0; i < k; ++i) {
    const Vec3& q = vertices[face[i]];
    p[i] = drop == 0 ? P2{q.y, q.z} : drop == 1 ? P2{q.z, q.x} : P2{q.x, q.y};
  }
  double area2 = 0;
  for (std::size_t i = 0; i < k; ++i) area2 += p[i].u * p[(i + 1) % k].v - p[(i + 1) % k].u * p[i].v;
  const double orient = area2 >= 0 ? 1.0 : -1.0;

  std::size_t start = 0;
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    bool clipped = false;
    for (std::size_t step = 0; step < m && !clipped; ++step) {
      const std::size_t i = (start + step) % m;
      const std::size_t a = ring[(i + m - 1) % m], b = ring[i], c = ring[(i + 1) % m];
      if (orient * cross2(p[a], p[b], p[c]) <= 0) continue;  // reflex or flat corner
      bool empty = true;
      for (std::size_t j = 0; j < m && empty; ++j) {
        const std::size_t q = ring[j];
        if (q == a || q == b || q == c) continue;
        if (inside_or_on(p[q], p[a], p[b], p[c], orient)) empty = false;
      }
      if (!empty) continue;
      out.push_back({face[a], face[b], face[c]});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      start = i % ring.size();
      clipped = true;
    }
    if (!clipped) return fan(ring);  // self-intersecting or degenerate outline
  }
  out.push_back({face[ring[0]], face[ring[1]], face[ring[2]]});
}

}  // namespace

TriangleMesh triangulate(const PolygonSoup& soup) {
  TriangleMesh mesh;
  mesh.vertices = soup.vertices;
  mesh.source = soup.source;
  mesh.triangles.reserve(soup.faces.size());
  const std::string name = soup.source.empty() ? std::string("mesh") : soup.source;
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    const auto& face = soup.faces[f];
    if (face.size() < 3)
      throw MeshError(name + ": face " + std::to_string(f) + " has " + std::to_string(face.size()) +
                      " vertices and cannot be triangulated (validate the mesh first)");
    for (VertexId v : face)
      if (v >= soup.vertices.size())
        throw MeshError(name + ": face " + std::to_string(f) + " uses vertex " + std::to_string(v) + " but there are " +
                        std::to_string(soup.vertices.size()) + " vertices (validate the mesh first)");
    if (face.size() == 3)
      mesh.triangles.push_back({face[0], face[1], face[2]});
    else
      ear_clip(soup.vertices, face, mesh.triangles);
  }
  return mesh;
}

Normalization normalize(TriangleMesh& mesh) {
  const std::string name = mesh.source.empty() ? std::string("mesh") : mesh.source;
  if (mesh.vertices.empty()) throw MeshError(name + ": cannot normalize a mesh without vertices");
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Vec3& p = mesh.vertices[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw MeshError(name + ": cannot normalize: vertex " + std::to_string(v) + " has a non-finite coordinate");
  }
  // Far outside unit scale squared distances overflow (r = inf would collapse every vertex onto
  // the centre) or underflow: first scale by a power of two, exactly, and compose it.
  if (const int k = detail::unit_scale_exponent(mesh.vertices); k != 0) {
    for (Vec3& p : mesh.vertices) p = {std::ldexp(p.x, k), std::ldexp(p.y, k), std::ldexp(p.z, k)};
    mesh.normalization.scale = std::ldexp(mesh.normalization.scale, k);
  }
  const Vec3 c = minimal_enclosing_sphere(mesh.vertices).center;
  // Scale by the farthest vertex from the centre (equal to the sphere radius up to rounding) so
  // that max |v| == 1 holds to the last bits.
  double r = 0;
  for (const Vec3& p : mesh.vertices) r = std::max(r, distance(p, c));
  if (!(r > 0)) throw MeshError(name + ": cannot normalize: all vertices coincide");
  const double s = 1.0 / r;
  for (Vec3& p : mesh.vertices) p = (p - c) * s;
  // q = (p - c0) s0 and q' = (q - c) s give q' = (p - (c0 + c / s0)) s0 s.
  Normalization& total = mesh.normalization;
  total.center = total.center + c / total.scale;
  total.scale *= s;
  if (!std::isfinite(total.scale) || !(total.scale > 0))
    throw MeshError(name +
                    ": cannot normalize: the mesh is too small or too large for double precision (its "
                    "scale factor to the unit sphere is " +
                    std::to_string(total.scale) + "); rescale the model");
  return total;
}

}  // namespace sfx
