// Protrusion tips (cap-likeness at scale r) and the curvature-geodesic distance f4.
#include <sfx/geodesic/features.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <string>
#include <tuple>

#include <sfx/error.hpp>
#include <sfx/geometry/mesh_geometry.hpp>

namespace sfx {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Spacing of the coarse centres at which cap is evaluated first, as a fraction of the scale r.
constexpr double kCentreSpacing = 1.0 / 6.0;

struct Incidence {  // vertex -> incident triangles, CSR
  std::vector<std::size_t> offsets;
  std::vector<FaceId> faces;
};

Incidence vertex_faces(const TriangleMesh& mesh) {
  Incidence inc;
  inc.offsets.assign(mesh.vertex_count() + 1, 0);
  for (const Triangle& t : mesh.triangles)
    for (VertexId v : t) ++inc.offsets[v + 1];
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) inc.offsets[v + 1] += inc.offsets[v];
  inc.faces.resize(inc.offsets.back());
  std::vector<std::size_t> fill(inc.offsets.begin(), inc.offsets.end() - 1);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (VertexId v : mesh.triangles[f]) inc.faces[fill[v]++] = static_cast<FaceId>(f);
  return inc;
}

// Part of triangle (a, b, c) where the linear interpolation of (sa, sb, sc) is positive:
// adds its area, area * centroid and area * unit normal.
void add_clipped(const Vec3& a, const Vec3& b, const Vec3& c, double sa, double sb, double sc, double& area,
                 Vec3& moment, Vec3& normal) {
  const Vec3 n = cross(b - a, c - a);
  const double full = 0.5 * norm(n);
  if (!(full > 0)) return;
  const Vec3 unit = n / (2 * full);
  const Vec3 centroid = (a + b + c) / 3.0;
  // Corner triangle at `p` cut by the zero line, with `p` on the other side from q and r.
  auto corner = [](const Vec3& p, const Vec3& q, const Vec3& r, double sp, double sq, double sr, double full_area,
                   double& part, Vec3& part_centroid) {
    const double tq = sp / (sp - sq), tr = sp / (sp - sr);
    part = full_area * tq * tr;
    part_centroid = (p + (p + (q - p) * tq) + (p + (r - p) * tr)) / 3.0;
  };
  const int positive = (sa > 0) + (sb > 0) + (sc > 0);
  double part = 0;
  Vec3 part_centroid;
  if (positive == 3) {
    part = full;
    part_centroid = centroid;
  } else if (positive == 1) {
    if (sa > 0)
      corner(a, b, c, sa, sb, sc, full, part, part_centroid);
    else if (sb > 0)
      corner(b, c, a, sb, sc, sa, full, part, part_centroid);
    else
      corner(c, a, b, sc, sa, sb, full, part, part_centroid);
  } else if (positive == 2) {
    double cut = 0;
    Vec3 cut_centroid;
    if (!(sa > 0))
      corner(a, b, c, sa, sb, sc, full, cut, cut_centroid);
    else if (!(sb > 0))
      corner(b, c, a, sb, sc, sa, full, cut, cut_centroid);
    else
      corner(c, a, b, sc, sa, sb, full, cut, cut_centroid);
    part = full - cut;
    if (!(part > 0)) return;
    part_centroid = (centroid * full - cut_centroid * cut) / part;
  } else {
    return;
  }
  area += part;
  moment += part_centroid * part;
  normal += unit * part;
}

void check_scale(double scale) {
  if (!(scale > 0) || !std::isfinite(scale))
    throw ConfigError("protrusion measure: 'scale' must be a positive length (got " + std::to_string(scale) + ")");
}

// cap(p) of protrusion_measure for single vertices. Triangles entirely inside the ball use
// precomputed area, centroid and normal; only the ones crossing the sphere are clipped.
class CapEvaluator {
 public:
  CapEvaluator(const TriangleMesh& mesh, double scale)
      : mesh_(mesh),
        r_(scale),
        r2_(scale * scale),
        disk_(kPi * scale * scale),
        adj_(vertex_adjacency(mesh)),
        inc_(vertex_faces(mesh)),
        vstamp_(mesh.vertex_count(), 0),
        fstamp_(mesh.face_count(), 0) {
    face_area_.resize(mesh.face_count());
    face_centroid_.resize(mesh.face_count());
    face_normal_.resize(mesh.face_count());
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
      const Triangle& t = mesh.triangles[f];
      const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
      const Vec3 n = cross(b - a, c - a);
      face_area_[f] = 0.5 * norm(n);
      face_centroid_[f] = (a + b + c) / 3.0;
      face_normal_[f] = face_area_[f] > 0 ? n / (2 * face_area_[f]) : Vec3();
    }
  }

  const VertexAdjacency& adjacency() const { return adj_; }

  double cap(VertexId v) {
    const std::size_t stamp = ++stamp_;
    const Vec3& p = mesh_.vertices[v];
    patch_.clear();
    stack_.assign(1, v);
    vstamp_[v] = stamp;
    // Membership is the geometric test alone, so a neighbour found outside now stays outside:
    // the edges inside S can be counted during the fill (from both ends).
    long edges2 = 0;
    while (!stack_.empty()) {
      const VertexId u = stack_.back();
      stack_.pop_back();
      patch_.push_back(u);
      for (std::size_t k = adj_.offsets[u]; k < adj_.offsets[u + 1]; ++k) {
        const VertexId w = adj_.neighbors[k];
        if (vstamp_[w] == stamp) {
          ++edges2;
          continue;
        }
        const Vec3 d = mesh_.vertices[w] - p;
        if (dot(d, d) < r2_) {
          vstamp_[w] = stamp;
          stack_.push_back(w);
          ++edges2;
        }
      }
    }

    long full_faces = 0;
    double area = 0;
    Vec3 moment, normal;
    for (VertexId u : patch_) {
      for (std::size_t k = inc_.offsets[u]; k < inc_.offsets[u + 1]; ++k) {
        const FaceId f = inc_.faces[k];
        if (fstamp_[f] == stamp) continue;
        fstamp_[f] = stamp;
        const Triangle& t = mesh_.triangles[f];
        const bool in0 = vstamp_[t[0]] == stamp, in1 = vstamp_[t[1]] == stamp, in2 = vstamp_[t[2]] == stamp;
        if (in0 && in1 && in2) {
          ++full_faces;
          area += face_area_[f];
          moment += face_centroid_[f] * face_area_[f];
          normal += face_normal_[f] * face_area_[f];
          continue;
        }
        // Vertices of a touched triangle outside S are outside the ball (an inside one would have
        // been reached along the triangle's edge), so r - |q - p| clips correctly.
        const Vec3 &a = mesh_.vertices[t[0]], &b = mesh_.vertices[t[1]], &c = mesh_.vertices[t[2]];
        const double sa = r_ - distance(a, p), sb = r_ - distance(b, p), sc = r_ - distance(c, p);
        add_clipped(a, b, c, in0 ? sa : std::min(0.0, sa), in1 ? sb : std::min(0.0, sb), in2 ? sc : std::min(0.0, sc),
                    area, moment, normal);
      }
    }
    const long chi = static_cast<long>(patch_.size()) - edges2 / 2 + full_faces;
    if (chi != 1 || !(area > 0)) return 0.0;
    const Vec3 centroid = moment / area;
    if (!(dot(centroid - p, normal) < 0)) return 0.0;
    return std::max(0.0, 1.0 - area / disk_);
  }

 private:
  const TriangleMesh& mesh_;
  double r_, r2_, disk_;
  VertexAdjacency adj_;
  Incidence inc_;
  std::vector<double> face_area_;
  std::vector<Vec3> face_centroid_, face_normal_;
  std::vector<std::size_t> vstamp_, fstamp_;
  std::size_t stamp_ = 0;
  std::vector<VertexId> patch_, stack_;
};

// Greedy Poisson-disk subset of the vertices with spacing `h`: vertices are taken in order of
// decreasing distance from `center` (ties: lower index), which does not depend on the pose, and
// kept when no kept vertex lies within h. A hash grid only speeds up the distance test.
std::vector<VertexId> poisson_centres(const TriangleMesh& mesh, const Vec3& center, double h) {
  const std::size_t n = mesh.vertex_count();
  std::vector<VertexId> order(n);
  std::vector<double> key(n);
  for (std::size_t v = 0; v < n; ++v) {
    order[v] = static_cast<VertexId>(v);
    key[v] = distance(mesh.vertices[v], center);
  }
  std::sort(order.begin(), order.end(),
            [&](VertexId a, VertexId b) { return key[a] != key[b] ? key[a] > key[b] : a < b; });
  auto cell = [h](const Vec3& p) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(p.x / h)),
                                    static_cast<long long>(std::floor(p.y / h)),
                                    static_cast<long long>(std::floor(p.z / h))};
  };
  std::map<std::array<long long, 3>, std::vector<VertexId>> grid;
  std::vector<VertexId> centres;
  const double h2 = h * h;
  for (VertexId v : order) {
    const Vec3& p = mesh.vertices[v];
    const auto c = cell(p);
    bool free = true;
    for (long long dx = -1; dx <= 1 && free; ++dx)
      for (long long dy = -1; dy <= 1 && free; ++dy)
        for (long long dz = -1; dz <= 1 && free; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (VertexId w : it->second) {
            const Vec3 d = mesh.vertices[w] - p;
            if (dot(d, d) < h2) {
              free = false;
              break;
            }
          }
        }
    if (!free) continue;
    grid[c].push_back(v);
    centres.push_back(v);
  }
  return centres;
}

// Each vertex's nearest centre along mesh edges (multi-source Dijkstra; ties: the centre whose
// front arrives first, i.e. the smaller label at equal distance).
std::vector<std::uint32_t> nearest_centre(const VertexAdjacency& adj, const std::vector<VertexId>& centres) {
  const std::size_t n = adj.offsets.size() - 1;
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<std::uint32_t> label(n, std::numeric_limits<std::uint32_t>::max());
  using Entry = std::tuple<double, std::uint32_t, VertexId>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (std::uint32_t i = 0; i < centres.size(); ++i) {
    dist[centres[i]] = 0;
    label[centres[i]] = i;
    queue.push({0.0, i, centres[i]});
  }
  while (!queue.empty()) {
    const auto [d, l, v] = queue.top();
    queue.pop();
    if (d > dist[v] || l != label[v]) continue;
    for (std::size_t k = adj.offsets[v]; k < adj.offsets[v + 1]; ++k) {
      const VertexId u = adj.neighbors[k];
      const double du = d + adj.lengths[k];
      if (du < dist[u] || (du == dist[u] && l < label[u])) {
        dist[u] = du;
        label[u] = l;
        queue.push({du, l, u});
      }
    }
  }
  return label;
}

}  // namespace

std::vector<double> protrusion_measure(const TriangleMesh& mesh, double scale) {
  check_scale(scale);
  CapEvaluator evaluator(mesh, scale);
  std::vector<double> cap(mesh.vertex_count());
  for (std::size_t v = 0; v < cap.size(); ++v) cap[v] = evaluator.cap(static_cast<VertexId>(v));
  return cap;
}

ProtrusionTips protrusion_tips(const TriangleMesh& mesh, double scale, double threshold) {
  check_scale(scale);
  if (!(threshold > 0 && threshold <= 1))
    throw ConfigError("protrusion tips: 'threshold' must lie in (0, 1] (got " + std::to_string(threshold) + ")");
  const std::size_t n = mesh.vertex_count();
  if (n == 0 || mesh.face_count() == 0)
    throw MeshError("protrusion tips: " + (mesh.source.empty() ? std::string("mesh") : mesh.source) +
                    ": the mesh has no triangles");
  const Vec3 center = surface_barycenter(mesh);
  CapEvaluator evaluator(mesh, scale);
  const VertexAdjacency& adj = evaluator.adjacency();

  ProtrusionTips tips;
  tips.measure.assign(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<double>& cap = tips.measure;
  auto measure = [&](VertexId v) {
    if (std::isnan(cap[v])) cap[v] = evaluator.cap(v);
    return cap[v];
  };
  // Strict order "stronger tip": larger cap, then farther from the barycenter, then lower index.
  auto stronger = [&](VertexId a, VertexId b) {
    if (cap[a] != cap[b]) return cap[a] > cap[b];
    const double da = distance(mesh.vertices[a], center), db = distance(mesh.vertices[b], center);
    if (da != db) return da > db;
    return a < b;
  };

  // Coarse level: cap at Poisson-disk centres, clusters over the centres' Voronoi adjacency.
  const std::vector<VertexId> centres = poisson_centres(mesh, center, scale * kCentreSpacing);
  for (VertexId c : centres) measure(c);
  const std::vector<std::uint32_t> label = nearest_centre(adj, centres);
  std::vector<std::vector<std::uint32_t>> neighbours(centres.size());
  std::vector<std::vector<VertexId>> cell(centres.size());
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t v = 0; v < n; ++v) {
    if (label[v] == none) continue;  // a component without a centre (meshes are validated as one)
    cell[label[v]].push_back(static_cast<VertexId>(v));
    for (std::size_t k = adj.offsets[v]; k < adj.offsets[v + 1]; ++k) {
      const std::uint32_t a = label[v], b = label[adj.neighbors[k]];
      if (a != b) neighbours[a].push_back(b);
    }
  }
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  std::vector<char> seen(centres.size(), 0);
  std::vector<std::uint32_t> stack;
  std::vector<std::uint32_t> best_centres;
  for (std::uint32_t i = 0; i < centres.size(); ++i) {
    if (seen[i] || cap[centres[i]] < threshold) continue;
    std::uint32_t best = i;
    stack.assign(1, i);
    seen[i] = 1;
    while (!stack.empty()) {
      const std::uint32_t c = stack.back();
      stack.pop_back();
      if (stronger(centres[c], centres[best])) best = c;
      for (std::uint32_t d : neighbours[c])
        if (!seen[d] && cap[centres[d]] >= threshold) {
          seen[d] = 1;
          stack.push_back(d);
        }
    }
    best_centres.push_back(best);
  }
  if (best_centres.empty()) {  // fallback: the strongest centre
    std::uint32_t best = 0;
    for (std::uint32_t i = 1; i < centres.size(); ++i)
      if (stronger(centres[i], centres[best])) best = i;
    best_centres.push_back(best);
    tips.fallback = true;
  }

  // Fine level: the strongest vertex of each winning centre's cell and of the adjacent cells.
  std::vector<VertexId> candidates;
  for (std::uint32_t b : best_centres) {
    VertexId best = centres[b];
    std::vector<std::uint32_t> around = neighbours[b];
    around.push_back(b);
    for (std::uint32_t c : around)
      for (VertexId v : cell[c]) {
        measure(v);
        if (stronger(v, best)) best = v;
      }
    candidates.push_back(best);
  }
  std::sort(candidates.begin(), candidates.end(), stronger);
  for (VertexId c : candidates) {
    bool near_stronger = false;
    for (VertexId kept : tips.vertices)
      if (distance(mesh.vertices[c], mesh.vertices[kept]) < scale) near_stronger = true;
    if (!near_stronger) tips.vertices.push_back(c);
  }
  return tips;
}

ScalarField curvature_geodesic_distance(const TriangleMesh& mesh, double scale, double threshold, GeodesicMethod method,
                                        ProtrusionTips* tips_out) {
  const MeshGeodesicSolver solver(mesh, method);  // first: it checks the mesh
  return curvature_geodesic_distance(solver, scale, threshold, tips_out);
}

ScalarField curvature_geodesic_distance(const GeodesicSolver& solver, double scale, double threshold,
                                        ProtrusionTips* tips_out) {
  const TriangleMesh& mesh = solver.mesh();
  ProtrusionTips tips = protrusion_tips(mesh, scale, threshold);
  ScalarField f;
  f.values = solver.distances_from(tips.vertices);
  for (double& x : f.values) x = -x;
  if (tips_out) *tips_out = std::move(tips);
  return f;
}

}  // namespace sfx
