#include "shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <unordered_map>
#include <utility>
#include <vector>

#include <sfx/error.hpp>

namespace sfx::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const std::string& what) {
  if (!ok) throw Error("sfx::testing shapes: " + what);
}

std::uint64_t edge_key(VertexId a, VertexId b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

// A surface of revolution around z: a pole, rings (rho, z) from bottom to top, a pole.
TriangleMesh revolution(const std::vector<std::pair<double, double>>& rings, double z_bottom, double z_top,
                        int slices) {
  TriangleMesh mesh;
  mesh.vertices.push_back({0, 0, z_bottom});
  for (const auto& [rho, z] : rings) {
    for (int s = 0; s < slices; ++s) {
      const double theta = 2 * kPi * s / slices;
      mesh.vertices.push_back({rho * std::cos(theta), rho * std::sin(theta), z});
    }
  }
  const auto top = VertexId(mesh.vertices.size());
  mesh.vertices.push_back({0, 0, z_top});
  auto ring = [&](std::size_t i, int s) { return VertexId(1 + i * slices + (s % slices)); };
  for (int s = 0; s < slices; ++s) mesh.triangles.push_back({0, ring(0, s + 1), ring(0, s)});
  for (std::size_t i = 0; i + 1 < rings.size(); ++i) {
    for (int s = 0; s < slices; ++s) {
      // Corners a (i,s), b (i,s+1), c (i+1,s+1), d (i+1,s): (b-a) x (c-a) points outward.
      const VertexId a = ring(i, s), b = ring(i, s + 1), c = ring(i + 1, s + 1), d = ring(i + 1, s);
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  }
  const std::size_t last = rings.size() - 1;
  for (int s = 0; s < slices; ++s) mesh.triangles.push_back({top, ring(last, s), ring(last, s + 1)});
  return mesh;
}

double smooth_min(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

}  // namespace

TriangleMesh icosphere(int subdivisions, double radius) {
  require(subdivisions >= 0 && subdivisions <= 8, "icosphere subdivisions must be in [0, 8]");
  require(radius > 0, "icosphere radius must be > 0");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh mesh;
  mesh.vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                   {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  mesh.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& p : mesh.vertices) p = p / norm(p);
  for (int level = 0; level < subdivisions; ++level) {
    std::unordered_map<std::uint64_t, VertexId> midpoint;
    auto mid = [&](VertexId a, VertexId b) {
      const auto key = edge_key(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      Vec3 m = (mesh.vertices[a] + mesh.vertices[b]) * 0.5;
      mesh.vertices.push_back(m / norm(m));
      const auto id = VertexId(mesh.vertices.size() - 1);
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<Triangle> next;
    next.reserve(mesh.triangles.size() * 4);
    for (const auto& tri : mesh.triangles) {
      const VertexId a = tri[0], b = tri[1], c = tri[2];
      const VertexId ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.push_back({a, ab, ca});
      next.push_back({b, bc, ab});
      next.push_back({c, ca, bc});
      next.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(next);
  }
  // Convex and centred at the origin: outward means the normal agrees with the centroid.
  for (auto& tri : mesh.triangles) {
    const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
    if (dot(cross(b - a, c - a), a + b + c) < 0) std::swap(tri[1], tri[2]);
  }
  for (auto& p : mesh.vertices) p = p * radius;
  mesh.source = "icosphere(" + std::to_string(subdivisions) + ")";
  return mesh;
}

TriangleMesh uv_sphere(int slices, int stacks, double radius) {
  require(slices >= 3 && stacks >= 2, "uv_sphere needs slices >= 3 and stacks >= 2");
  require(radius > 0, "uv_sphere radius must be > 0");
  std::vector<std::pair<double, double>> rings;
  for (int i = 1; i < stacks; ++i) {
    const double polar = kPi * i / stacks;  // from the south pole
    rings.push_back({radius * std::sin(polar), -radius * std::cos(polar)});
  }
  auto mesh = revolution(rings, -radius, radius, slices);
  mesh.source = "uv_sphere";
  return mesh;
}

TriangleMesh capsule(double radius, double length, int slices, int cap_stacks, int body_stacks) {
  require(radius > 0 && length >= 0, "capsule needs radius > 0 and length >= 0");
  require(slices >= 3 && cap_stacks >= 1 && body_stacks >= 1,
          "capsule needs slices >= 3, cap_stacks >= 1, body_stacks >= 1");
  const double half = length / 2;
  std::vector<std::pair<double, double>> rings;
  for (int i = 1; i <= cap_stacks; ++i) {  // bottom hemisphere, ending at the equator
    const double polar = 0.5 * kPi * i / cap_stacks;
    rings.push_back({radius * std::sin(polar), -half - radius * std::cos(polar)});
  }
  if (length > 0) {
    for (int i = 1; i <= body_stacks; ++i) rings.push_back({radius, -half + length * i / body_stacks});
  }
  for (int i = cap_stacks - 1; i >= 1; --i) {  // top hemisphere, above the top equator
    const double polar = 0.5 * kPi * i / cap_stacks;
    rings.push_back({radius * std::sin(polar), half + radius * std::cos(polar)});
  }
  auto mesh = revolution(rings, -half - radius, half + radius, slices);
  mesh.source = "capsule";
  return mesh;
}

TriangleMesh torus(double major_radius, double minor_radius, int major_segments, int minor_segments) {
  require(major_radius > minor_radius && minor_radius > 0, "torus needs R > r > 0");
  require(major_segments >= 3 && minor_segments >= 3, "torus needs >= 3 segments each way");
  TriangleMesh mesh;
  for (int i = 0; i < major_segments; ++i) {
    const double theta = 2 * kPi * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      const double phi = 2 * kPi * j / minor_segments;
      const double rho = major_radius + minor_radius * std::cos(phi);
      mesh.vertices.push_back({rho * std::cos(theta), rho * std::sin(theta), minor_radius * std::sin(phi)});
    }
  }
  auto id = [&](int i, int j) { return VertexId((i % major_segments) * minor_segments + (j % minor_segments)); };
  for (int i = 0; i < major_segments; ++i) {
    for (int j = 0; j < minor_segments; ++j) {
      // d_theta x d_phi is the outward normal.
      const VertexId a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  }
  mesh.source = "torus";
  return mesh;
}

TriangleMesh marching_tetrahedra(const ImplicitFunction& phi, const Vec3& lo, const Vec3& hi, double cell) {
  require(cell > 0 && hi.x > lo.x && hi.y > lo.y && hi.z > lo.z,
          "marching_tetrahedra needs cell > 0 and a non-empty box");
  const auto count = [&](double extent) { return std::size_t(std::ceil(extent / cell)) + 1; };
  const std::size_t nx = count(hi.x - lo.x), ny = count(hi.y - lo.y), nz = count(hi.z - lo.z);
  require(nx * ny * nz <= std::size_t(1) << 26, "marching_tetrahedra grid too large; raise cell");
  auto point = [&](std::size_t i, std::size_t j, std::size_t k) {
    return Vec3{lo.x + double(i) * cell, lo.y + double(j) * cell, lo.z + double(k) * cell};
  };
  auto gid = [&](std::size_t i, std::size_t j, std::size_t k) { return i + nx * (j + ny * k); };
  std::vector<double> value(nx * ny * nz);
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const double v = phi(point(i, j, k));
        require(std::isfinite(v), "implicit function is not finite at a grid point");
        const bool boundary = i == 0 || j == 0 || k == 0 || i + 1 == nx || j + 1 == ny || k + 1 == nz;
        require(!boundary || v > 0, "implicit surface reaches the box boundary; enlarge the box");
        value[gid(i, j, k)] = v;
      }
  auto position = [&](std::size_t g) {
    const std::size_t i = g % nx, j = (g / nx) % ny, k = g / (nx * ny);
    return point(i, j, k);
  };
  auto inside = [&](std::size_t g) { return value[g] < 0; };  // 0 counts as outside

  TriangleMesh mesh;
  std::unordered_map<std::uint64_t, VertexId> edge_vertex;
  const std::uint64_t total = nx * ny * nz;
  auto crossing = [&](std::size_t in, std::size_t out) {
    const std::uint64_t key = std::min(in, out) * total + std::max(in, out);
    auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    // Kept off the grid vertices so that no face degenerates (topology depends on signs only).
    double t = value[in] / (value[in] - value[out]);
    t = std::clamp(t, 0.1, 0.9);
    mesh.vertices.push_back(position(in) * (1 - t) + position(out) * t);
    const auto id = VertexId(mesh.vertices.size() - 1);
    edge_vertex.emplace(key, id);
    return id;
  };
  auto add_quad = [&](const std::array<VertexId, 4>& q) {
    // Split along the shorter diagonal.
    const auto& p = mesh.vertices;
    if (distance(p[q[0]], p[q[2]]) <= distance(p[q[1]], p[q[3]])) {
      mesh.triangles.push_back({q[0], q[1], q[2]});
      mesh.triangles.push_back({q[0], q[2], q[3]});
    } else {
      mesh.triangles.push_back({q[1], q[2], q[3]});
      mesh.triangles.push_back({q[1], q[3], q[0]});
    }
  };

  const int permutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (std::size_t k = 0; k + 1 < nz; ++k)
    for (std::size_t j = 0; j + 1 < ny; ++j)
      for (std::size_t i = 0; i + 1 < nx; ++i) {
        for (const auto& perm : permutations) {
          // Freudenthal tetrahedron: walk from corner (0,0,0) to (1,1,1) one axis at a time.
          std::array<std::size_t, 4> g;
          std::size_t c[3] = {i, j, k};
          g[0] = gid(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[perm[s]];
            g[s + 1] = gid(c[0], c[1], c[2]);
          }
          std::array<std::size_t, 4> in_set, out_set;
          int n_in = 0, n_out = 0;
          for (auto v : g) (inside(v) ? in_set[n_in++] : out_set[n_out++]) = v;
          if (n_in == 0 || n_out == 0) continue;
          if (n_in == 1 || n_out == 1) {
            const bool single_inside = n_in == 1;
            const std::size_t s = single_inside ? in_set[0] : out_set[0];
            const auto& others = single_inside ? out_set : in_set;
            std::array<VertexId, 3> tri;
            std::array<Vec3, 3> mid;
            for (int m = 0; m < 3; ++m) {
              tri[m] = single_inside ? crossing(s, others[m]) : crossing(others[m], s);
              mid[m] = (position(s) + position(others[m])) * 0.5;
            }
            // Orientation decided on the planar midpoint triangle, which strictly separates s.
            const double side = dot(cross(mid[1] - mid[0], mid[2] - mid[0]), position(s) - mid[0]);
            const bool toward_s = side > 0;
            // The normal must point outside: toward s when s is outside, away when inside.
            if (toward_s == single_inside) std::swap(tri[1], tri[2]);
            mesh.triangles.push_back(tri);
          } else {
            const std::size_t a = in_set[0], b = in_set[1], cc = out_set[0], d = out_set[1];
            std::array<VertexId, 4> q = {crossing(a, cc), crossing(b, cc), crossing(b, d), crossing(a, d)};
            // The midpoints form a planar parallelogram parallel to ab and cd, between them.
            const Vec3 m0 = (position(a) + position(cc)) * 0.5, m1 = (position(b) + position(cc)) * 0.5,
                       m3 = (position(a) + position(d)) * 0.5;
            if (dot(cross(m1 - m0, m3 - m0), position(cc) - m0) < 0) std::swap(q[1], q[3]);
            add_quad(q);
          }
        }
      }
  mesh.source = "marching_tetrahedra";
  return mesh;
}

TriangleMesh genus_surface(int genus, double cell) {
  require(genus >= 1 && genus <= 6, "genus_surface genus must be in [1, 6]");
  require(cell > 0 && cell <= 0.12, "genus_surface cell must be in (0, 0.12] to resolve the tubes");
  const double R = 1.0, r = 0.35;
  std::vector<double> centers;
  for (int i = 0; i < genus; ++i) centers.push_back(2.0 * i - (genus - 1));
  auto phi = [&](const Vec3& p) {
    double d = std::numeric_limits<double>::infinity();
    for (double cx : centers) {
      const double q = std::hypot(p.x - cx, p.y) - R;
      const double t = std::hypot(q, p.z) - r;
      d = std::isinf(d) ? t : smooth_min(d, t, 0.2);
    }
    return d;
  };
  const double margin = 0.3 + 2 * cell;
  const double half_x = (genus - 1) + R + r + margin, half_y = R + r + margin, half_z = r + margin;
  auto mesh = marching_tetrahedra(phi, {-half_x, -half_y, -half_z}, {half_x, half_y, half_z}, cell);
  mesh.source = "genus_surface(" + std::to_string(genus) + ")";
  return mesh;
}

TriangleMesh star(int arms, double cell, double ball_radius, double arm_radius, double arm_length) {
  require(arms >= 3 && arms <= 8, "star arms must be in [3, 8]");
  require(cell > 0 && arm_radius > 2 * cell, "star cell must be < arm_radius / 2");
  require(ball_radius > arm_radius && arm_length > ball_radius + arm_radius,
          "star needs ball_radius > arm_radius and arm_length > ball_radius + arm_radius");
  std::vector<Vec3> dirs;
  for (int i = 0; i < arms; ++i) {
    const double a = 2 * kPi * i / arms;
    dirs.push_back({std::cos(a), std::sin(a), 0});
  }
  auto phi = [&](const Vec3& p) {
    double d = norm(p) - ball_radius;
    for (const auto& u : dirs) {
      const double h = std::clamp(dot(p, u), 0.0, arm_length);
      d = std::min(d, norm(p - u * h) - arm_radius);
    }
    return d;
  };
  const double margin = 0.2 + 2 * cell;
  const double half_xy = arm_length + arm_radius + margin, half_z = ball_radius + margin;
  auto mesh = marching_tetrahedra(phi, {-half_xy, -half_xy, -half_z}, {half_xy, half_xy, half_z}, cell);
  mesh.source = "star(" + std::to_string(arms) + ")";
  return mesh;
}

Vec3 Similarity::apply(const Vec3& p) const {
  Vec3 q;
  q.x = rotation[0][0] * p.x + rotation[0][1] * p.y + rotation[0][2] * p.z;
  q.y = rotation[1][0] * p.x + rotation[1][1] * p.y + rotation[1][2] * p.z;
  q.z = rotation[2][0] * p.x + rotation[2][1] * p.y + rotation[2][2] * p.z;
  return q * scale + translation;
}

Similarity random_similarity(std::uint64_t seed, double min_scale, double max_scale, double max_translation) {
  require(min_scale > 0 && max_scale >= min_scale && max_translation >= 0,
          "random_similarity needs 0 < min_scale <= max_scale and max_translation >= 0");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  // A normalized Gaussian quaternion is a uniformly distributed rotation.
  double w, x, y, z, n;
  do {
    w = normal(rng), x = normal(rng), y = normal(rng), z = normal(rng);
    n = std::sqrt(w * w + x * x + y * y + z * z);
  } while (n < 1e-9);
  w /= n, x /= n, y /= n, z /= n;
  Similarity s;
  s.rotation = {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                 {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                 {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  s.scale = min_scale * std::pow(max_scale / min_scale, unit(rng));
  std::uniform_real_distribution<double> shift(-max_translation, max_translation);
  s.translation = {shift(rng), shift(rng), shift(rng)};
  return s;
}

TriangleMesh transformed(const TriangleMesh& mesh, const Similarity& similarity) {
  TriangleMesh out = mesh;
  for (auto& p : out.vertices) p = similarity.apply(p);
  return out;
}

TriangleMesh normalize_copy(const TriangleMesh& mesh) {
  require(!mesh.vertices.empty(), "normalize_copy of an empty mesh");
  Vec3 lo = mesh.vertices.front(), hi = lo;
  for (const auto& p : mesh.vertices) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Vec3 center = (lo + hi) * 0.5;
  double radius = 0;
  for (const auto& p : mesh.vertices) radius = std::max(radius, distance(p, center));
  require(radius > 0, "normalize_copy of a mesh with all vertices at one point");
  TriangleMesh out = mesh;
  for (auto& p : out.vertices) p = (p - center) / radius;
  out.normalization.center = center;
  out.normalization.scale = 1.0 / radius;
  return out;
}

double mesh_area(const TriangleMesh& mesh) {
  double area = 0;
  for (const auto& t : mesh.triangles)
    area += triangle_area(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
  return area;
}

Vec3 area_barycenter(const TriangleMesh& mesh) {
  Vec3 sum;
  double area = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const double w = triangle_area(a, b, c);
    sum += (a + b + c) * (w / 3.0);
    area += w;
  }
  require(area > 0, "area_barycenter of a mesh with zero area");
  return sum / area;
}

double signed_volume(const TriangleMesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles) v += dot(mesh.vertices[t[0]], cross(mesh.vertices[t[1]], mesh.vertices[t[2]]));
  return v / 6.0;
}

int euler_characteristic(const TriangleMesh& mesh) {
  std::vector<std::uint64_t> edges;
  edges.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) edges.push_back(edge_key(t[i], t[(i + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  const auto e = std::size_t(std::unique(edges.begin(), edges.end()) - edges.begin());
  return int(mesh.vertices.size()) - int(e) + int(mesh.triangles.size());
}

std::size_t connected_component_count(const TriangleMesh& mesh) {
  std::vector<VertexId> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](VertexId x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) {
      used[t[i]] = true;
      const auto a = find(t[i]), b = find(t[(i + 1) % 3]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::size_t components = 0;
  for (VertexId v = 0; v < parent.size(); ++v) components += used[v] && find(v) == v;
  return components;
}

int mesh_genus(const TriangleMesh& mesh) { return (2 - euler_characteristic(mesh)) / 2; }

std::string manifold_problem(const TriangleMesh& mesh) {
  std::ostringstream msg;
  const std::size_t n = mesh.vertices.size();
  std::vector<bool> used(n, false);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    for (auto v : t) {
      if (v >= n) {
        msg << "face " << f << " references vertex " << v << " of " << n;
        return msg.str();
      }
      used[v] = true;
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      msg << "face " << f << " repeats a vertex";
      return msg.str();
    }
    const double area = triangle_area(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    if (!(area > 0)) {
      msg << "face " << f << " has zero area";
      return msg.str();
    }
  }
  for (std::size_t v = 0; v < n; ++v)
    if (!used[v]) {
      msg << "vertex " << v << " is not used by any face";
      return msg.str();
    }
  // Every directed edge once and its reverse once: closed, edge-manifold, consistently oriented.
  std::vector<std::uint64_t> directed;
  directed.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) directed.push_back((std::uint64_t(t[i]) << 32) | t[(i + 1) % 3]);
  std::sort(directed.begin(), directed.end());
  for (std::size_t i = 0; i < directed.size(); ++i) {
    const auto a = VertexId(directed[i] >> 32), b = VertexId(directed[i] & 0xffffffffu);
    if (i + 1 < directed.size() && directed[i + 1] == directed[i]) {
      msg << "directed edge (" << a << ", " << b << ") is used twice (inconsistent orientation or non-manifold edge)";
      return msg.str();
    }
    const std::uint64_t reverse = (std::uint64_t(b) << 32) | a;
    if (!std::binary_search(directed.begin(), directed.end(), reverse)) {
      msg << "edge (" << a << ", " << b << ") has no opposite half-edge (boundary or orientation flip)";
      return msg.str();
    }
  }
  // Vertex manifoldness: the link of each vertex is a single cycle.
  std::vector<std::pair<VertexId, std::pair<VertexId, VertexId>>> link;
  link.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) link.push_back({t[i], {t[(i + 1) % 3], t[(i + 2) % 3]}});
  std::sort(link.begin(), link.end());
  for (std::size_t begin = 0; begin < link.size();) {
    std::size_t end = begin;
    while (end < link.size() && link[end].first == link[begin].first) ++end;
    std::map<VertexId, VertexId> next;
    for (std::size_t i = begin; i < end; ++i) next[link[i].second.first] = link[i].second.second;
    std::size_t steps = 0;
    VertexId start = link[begin].second.first, at = start;
    do {
      auto it = next.find(at);
      if (it == next.end()) break;
      at = it->second;
      ++steps;
    } while (at != start && steps <= next.size());
    if (steps != next.size()) {
      msg << "vertex " << link[begin].first << " is not a manifold vertex (its faces form "
          << "more than one fan)";
      return msg.str();
    }
    begin = end;
  }
  return {};
}

ScalarField height_field(const TriangleMesh& mesh, const Vec3& direction) {
  ScalarField f;
  f.values.reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) f.values.push_back(dot(p, direction));
  return f;
}

ScalarField distance_field(const TriangleMesh& mesh, const Vec3& point) {
  ScalarField f;
  f.values.reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) f.values.push_back(distance(p, point));
  return f;
}

}  // namespace sfx::testing
