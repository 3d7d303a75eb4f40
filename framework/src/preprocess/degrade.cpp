// Deterministic degradations (see degrade.hpp). All randomness comes from SplitMix64 words
// (synth/random.hpp), never from std:: distributions, so results match across platforms.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sfx/error.hpp>
#include <sfx/preprocess/degrade.hpp>
#include <sfx/preprocess/preprocess.hpp>
#include <unordered_map>

#include "core/union_find.hpp"
#include "preprocess/steps.hpp"
#include "synth/random.hpp"

namespace sfx {
namespace {

using detail::UnionFind;

using synth::Random;

std::uint64_t seed_of(const Params& p) { return static_cast<std::uint64_t>(p.get_int("seed")); }

std::uint64_t edge_key(VertexId a, VertexId b) {
  return static_cast<std::uint64_t>(std::min(a, b)) << 32 | std::max(a, b);
}

// Components and sum of genera of the kept faces (a surface with boundary: chi = 2c - 2g - b,
// b the boundary loops). A new hole must leave both unchanged: it is a disc, not a cut through
// a thin part or around a handle.
struct Topology {
  std::size_t components = 0;
  long genus = 0;
  bool operator==(const Topology& o) const { return components == o.components && genus == o.genus; }
};

Topology topology(const PolygonSoup& soup, const std::vector<char>& keep) {
  const std::size_t n = soup.vertices.size();
  UnionFind parts(n);
  std::vector<char> used(n, 0);
  std::unordered_map<std::uint64_t, int> uses;
  long faces = 0;
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    if (!keep[f]) continue;
    ++faces;
    const auto& face = soup.faces[f];
    for (std::size_t i = 0; i < face.size(); ++i) {
      used[face[i]] = 1;
      parts.unite(face[i], face[0]);
      ++uses[edge_key(face[i], face[(i + 1) % face.size()])];
    }
  }
  // Boundary loops: components of the graph of boundary edges.
  UnionFind loop(n);
  std::vector<char> on_boundary(n, 0);
  for (const auto& [key, k] : uses)
    if (k == 1) {
      const auto a = static_cast<std::size_t>(key >> 32), b = static_cast<std::size_t>(key & 0xffffffffu);
      loop.unite(a, b);
      on_boundary[a] = on_boundary[b] = 1;
    }
  long vertices = 0, components = 0, loops = 0;
  for (std::size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    ++vertices;
    components += parts.find(v) == v;
    loops += on_boundary[v] && loop.find(v) == v;
  }
  const long chi = vertices - static_cast<long>(uses.size()) + faces;
  return {static_cast<std::size_t>(components), (2 * components - loops - chi) / 2};
}

// Each vertex's neighbours along face edges (with repeats: only reachability matters).
std::vector<std::vector<VertexId>> vertex_neighbours(const PolygonSoup& soup) {
  std::vector<std::vector<VertexId>> adjacent(soup.vertices.size());
  for (const auto& f : soup.faces)
    for (std::size_t i = 0; i < f.size(); ++i) {
      adjacent[f[i]].push_back(f[(i + 1) % f.size()]);
      adjacent[f[(i + 1) % f.size()]].push_back(f[i]);
    }
  return adjacent;
}

// Marks the vertices within r of the centre reached through such vertices; `stack` is reused.
void mark_disc(const PolygonSoup& soup, const std::vector<std::vector<VertexId>>& adjacent, VertexId centre, double r,
               std::vector<char>& removed, std::vector<VertexId>& stack) {
  const Vec3 c = soup.vertices[centre];
  removed[centre] = 1;
  stack.assign(1, centre);
  while (!stack.empty()) {
    const VertexId v = stack.back();
    stack.pop_back();
    for (VertexId w : adjacent[v])
      if (!removed[w] && distance(soup.vertices[w], c) <= r) {
        removed[w] = 1;
        stack.push_back(w);
      }
  }
}

// `keep` without the faces touching removed vertices; then also without the faces of vertices
// left with more than two boundary edges (separate fans: pinched), until none is.
std::vector<char> without_touching_faces(const PolygonSoup& soup, const std::vector<char>& keep,
                                         std::vector<char>& removed) {
  const std::size_t n = soup.vertices.size();
  std::vector<char> trial = keep;
  for (;;) {
    for (std::size_t f = 0; f < soup.faces.size(); ++f)
      if (trial[f])
        for (VertexId v : soup.faces[f])
          if (removed[v]) trial[f] = 0;
    std::unordered_map<std::uint64_t, int> uses;
    for (std::size_t f = 0; f < soup.faces.size(); ++f)
      if (trial[f])
        for (std::size_t i = 0; i < soup.faces[f].size(); ++i)
          ++uses[edge_key(soup.faces[f][i], soup.faces[f][(i + 1) % soup.faces[f].size()])];
    std::vector<int> boundary_edges(n, 0);
    for (const auto& [key, k] : uses)
      if (k == 1) {
        ++boundary_edges[key >> 32];
        ++boundary_edges[key & 0xffffffffu];
      }
    bool changed = false;
    for (std::size_t v = 0; v < n; ++v)
      if (boundary_edges[v] > 2 && !removed[v]) {
        removed[v] = 1;
        changed = true;
      }
    if (!changed) return trial;
  }
}

void punch_holes(PolygonSoup& soup, const Params& params) {
  const std::size_t n = soup.vertices.size();
  const double diagonal = detail::bbox_diagonal(soup.vertices);
  const auto count = static_cast<std::size_t>(params.get_int("count"));
  const double r_min = params.get_real("min_radius") * diagonal, r_max = params.get_real("max_radius") * diagonal;
  const std::vector<std::vector<VertexId>> adjacent = vertex_neighbours(soup);
  Random random(seed_of(params));
  std::vector<char> keep(soup.faces.size(), 1);
  const Topology before = topology(soup, keep);
  std::vector<VertexId> stack;
  constexpr int kAttempts = 20;
  // Radii grow evenly from min_radius to max_radius (one hole: max_radius).
  for (std::size_t h = 0; h < count; ++h) {
    const double r =
        count == 1 ? r_max : r_min + (r_max - r_min) * static_cast<double>(h) / static_cast<double>(count - 1);
    // A centre whose disc would change the topology is retried elsewhere.
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      std::vector<char> removed(n, 0);
      mark_disc(soup, adjacent, static_cast<VertexId>(random.below(n)), r, removed, stack);
      std::vector<char> trial = without_touching_faces(soup, keep, removed);
      if (trial != keep && topology(soup, trial) == before) {
        keep = std::move(trial);
        break;
      }
    }
  }
  std::vector<std::vector<VertexId>> faces;
  for (std::size_t f = 0; f < soup.faces.size(); ++f)
    if (keep[f]) faces.push_back(std::move(soup.faces[f]));
  if (faces.size() == soup.faces.size())
    throw MeshError("no hole could be punched without cutting off a part or a handle (" + std::to_string(kAttempts) +
                    " centres tried per hole); lower max_radius");
  soup.faces = std::move(faces);
  soup.face_lines.clear();
  detail::remove_unreferenced_vertices(soup);
}

void split_components(PolygonSoup& soup, const Params& params) {
  Vec3 lo = soup.vertices.front(), hi = lo;
  for (const Vec3& p : soup.vertices) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double diagonal = distance(lo, hi);
  const Vec3 centre = (lo + hi) * 0.5;
  const double s = params.get_real("size") * diagonal;
  const double d = (0.5 + params.get_real("distance")) * diagonal;
  const Vec3 axes[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  const auto count = params.get_int("count");
  for (std::int64_t i = 0; i < count; ++i) {
    // Shells beyond the sixth go farther out on the same axes.
    const Vec3 c = centre + axes[i % 6] * (d * static_cast<double>(1 + i / 6));
    const auto base = static_cast<VertexId>(soup.vertices.size());
    for (const Vec3& a : axes) soup.vertices.push_back(c + a * s);
    // Octahedron over +x(0) +y(1) +z(2) -x(3) -y(4) -z(5), counter-clockwise seen from outside.
    const VertexId tris[8][3] = {{0, 1, 2}, {1, 3, 2}, {3, 4, 2}, {4, 0, 2},
                                 {1, 0, 5}, {3, 1, 5}, {4, 3, 5}, {0, 4, 5}};
    for (const auto& t : tris) soup.faces.push_back({base + t[0], base + t[1], base + t[2]});
  }
  soup.face_lines.clear();
  soup.vertex_lines.clear();
}

void flip_faces(PolygonSoup& soup, const Params& params) {
  const std::size_t n = soup.faces.size();
  const auto k = static_cast<std::size_t>(std::llround(params.get_real("fraction") * static_cast<double>(n)));
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  Random random(seed_of(params));
  for (std::size_t i = 0; i < k; ++i) {  // partial Fisher-Yates: the first k are a uniform sample
    std::swap(order[i], order[i + random.below(n - i)]);
    std::reverse(soup.faces[order[i]].begin(), soup.faces[order[i]].end());
  }
}

void to_soup(PolygonSoup& soup, const Params& params) {
  Random random(seed_of(params));
  const double jitter = params.get_real("jitter") * detail::bbox_diagonal(soup.vertices);
  std::vector<std::vector<VertexId>> faces = soup.faces;
  const auto extra =
      static_cast<std::size_t>(std::llround(params.get_real("duplicate_fraction") * static_cast<double>(faces.size())));
  for (std::size_t i = 0; i < extra; ++i) {
    std::vector<VertexId> copy = faces[random.below(soup.faces.size())];
    faces.push_back(std::move(copy));
  }
  if (params.get_bool("shuffle"))
    for (std::size_t i = faces.size(); i > 1; --i) std::swap(faces[i - 1], faces[random.below(i)]);
  std::vector<Vec3> vertices;
  for (auto& f : faces)
    for (VertexId& v : f) {
      Vec3 p = soup.vertices[v];
      if (jitter > 0)
        p += Vec3{random.uniform(-jitter, jitter), random.uniform(-jitter, jitter), random.uniform(-jitter, jitter)};
      v = static_cast<VertexId>(vertices.size());
      vertices.push_back(p);
    }
  soup.vertices = std::move(vertices);
  soup.faces = std::move(faces);
  soup.face_lines.clear();
  soup.vertex_lines.clear();
}

void sample_points(PolygonSoup& soup, const Params& params) {
  const TriangleMesh mesh = triangulate(soup);
  std::vector<double> cumulative(mesh.triangles.size());
  double total = 0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    total += triangle_area(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    cumulative[f] = total;
  }
  if (!(total > 0)) throw MeshError("the surface has zero area");
  Random random(seed_of(params));
  const auto count = static_cast<std::size_t>(params.get_int("count"));
  PolygonSoup out;
  out.source = soup.source;
  out.vertices.reserve(count);
  out.normals.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double u = random.unit() * total;
    const auto f =
        static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
    const Triangle& t = mesh.triangles[std::min(f, mesh.triangles.size() - 1)];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    // Uniform on the triangle: (1 - sqrt(r1), sqrt(r1)(1 - r2), sqrt(r1) r2).
    const double r1 = std::sqrt(random.unit()), r2 = random.unit();
    out.vertices.push_back(a * (1 - r1) + b * (r1 * (1 - r2)) + c * (r1 * r2));
    const Vec3 n = cross(b - a, c - a);
    out.normals.push_back(n / norm(n));
  }
  soup = std::move(out);
}

void add_noise(PolygonSoup& soup, const Params& params) {
  const double amplitude = params.get_real("amplitude") * detail::bbox_diagonal(soup.vertices);
  std::vector<Vec3> normal(soup.vertices.size(), Vec3{0, 0, 0});
  for (const auto& f : soup.faces)
    for (std::size_t i = 1; i + 1 < f.size(); ++i) {
      const Vec3 n = cross(soup.vertices[f[i]] - soup.vertices[f[0]], soup.vertices[f[i + 1]] - soup.vertices[f[0]]);
      normal[f[0]] += n;
      normal[f[i]] += n;
      normal[f[i + 1]] += n;
    }
  Random random(seed_of(params));
  for (std::size_t v = 0; v < soup.vertices.size(); ++v) {
    const double length = norm(normal[v]);
    const double shift = random.uniform(-amplitude, amplitude);
    if (length > 0) soup.vertices[v] += normal[v] * (shift / length);
  }
}

Params complete(const DegradeStepInfo& info, const Params& given, const std::string& context) {
  Params out = default_params(info.schema);
  for (const auto& [name, value] : given.values()) {
    if (!out.has(name)) throw ConfigError(context + "unknown parameter '" + name + "'");
    out.set(name, value);
  }
  return out;
}

}  // namespace

PolygonSoup degrade(const TriangleMesh& mesh, const std::vector<DegradeStep>& steps) {
  PolygonSoup soup;
  soup.source = mesh.source;
  soup.vertices = mesh.vertices;
  soup.faces.reserve(mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) soup.faces.push_back({t[0], t[1], t[2]});
  const std::string name = mesh.source.empty() ? std::string("mesh") : mesh.source;
  for (const DegradeStep& step : steps) {
    const std::string context = name + ": degrade step '" + step.name + "': ";
    const DegradeStepInfo* info = find_degrade_step(step.name);
    if (!info) {
      std::string known;
      for (const auto& s : degrade_steps()) known += (known.empty() ? "" : ", ") + s.name;
      throw MeshError(context + "unknown step (steps: " + known + ")");
    }
    if (soup.faces.empty())
      throw MeshError(context + "the previous steps left no faces (sample-points must be the last step)");
    const Params params = complete(*info, step.params, context);
    try {
      if (step.name == "punch-holes")
        punch_holes(soup, params);
      else if (step.name == "split-components")
        split_components(soup, params);
      else if (step.name == "flip-faces")
        flip_faces(soup, params);
      else if (step.name == "to-soup")
        to_soup(soup, params);
      else if (step.name == "sample-points")
        sample_points(soup, params);
      else if (step.name == "noise")
        add_noise(soup, params);
      else if (step.name == "simplify") {
        StepReport ignored;
        soup = detail::simplify_soup(std::move(soup), params, ignored);
      }
    } catch (const MeshError& e) {
      const std::string what = e.what();
      throw MeshError(what.rfind(name, 0) == 0 ? what : context + what);
    }
    if (soup.faces.empty() && step.name != "sample-points")
      throw MeshError(context + "no face is left (the holes or the fraction are too large)");
  }
  return soup;
}

}  // namespace sfx
