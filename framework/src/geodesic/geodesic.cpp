// MeshGeodesicSolver (input checks, dispatch to one engine), farthest-point sampling and the
// normalized integral geodesic distance f3.
#include <sfx/geodesic/geodesic.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <sfx/core/text.hpp>
#include <sfx/error.hpp>
#include <sfx/geometry/mesh_geometry.hpp>
#include <sfx/plugin.hpp>

#include "core/union_find.hpp"
#include "geodesic/backend.hpp"

namespace sfx {

namespace {
constexpr double kIntegralGeodesicConstantSpread = 0.02;
}  // namespace

const char* to_string(GeodesicMethod method) {
  switch (method) {
    case GeodesicMethod::heat:
      return "heat";
    case GeodesicMethod::exact:
      return "exact";
    case GeodesicMethod::dijkstra:
      return "dijkstra";
  }
  return "?";
}

std::vector<std::string> geodesic_method_names() { return {"heat", "exact", "dijkstra"}; }

GeodesicMethod parse_geodesic_method(const std::string& name) {
  if (name == "heat") return GeodesicMethod::heat;
  if (name == "exact") return GeodesicMethod::exact;
  if (name == "dijkstra") return GeodesicMethod::dijkstra;
  throw ConfigError("unknown geodesic method '" + name + "': expected " + join_alternatives(geodesic_method_names()));
}

namespace detail {

std::string geodesic_context(const TriangleMesh& mesh, GeodesicMethod method) {
  return std::string("geodesic distances (") + to_string(method) +
         "): " + (mesh.source.empty() ? std::string("mesh") : mesh.source) + ": ";
}

}  // namespace detail

namespace {

// The engines assume what the framework's validation guarantees; check it again here because the
// solver is also called directly (tests, other framework code), and a violation would otherwise
// give infinite or meaningless distances.
void check_mesh(const TriangleMesh& mesh, GeodesicMethod method) {
  const std::string context = detail::geodesic_context(mesh, method);
  const std::size_t n = mesh.vertex_count();
  if (n == 0 || mesh.face_count() == 0)
    throw MeshError(context + "the mesh has " + std::to_string(n) + " vertices and " +
                    std::to_string(mesh.face_count()) + " triangles; geodesics need a non-empty surface");
  std::vector<char> used(n, 0);
  detail::UnionFind parts(n);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    for (VertexId v : t)
      if (v >= n)
        throw MeshError(context + "triangle " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                        ", but the mesh has only " + std::to_string(n) + " vertices");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw MeshError(context + "triangle " + std::to_string(f) + " repeats a vertex; remove degenerate triangles");
    for (VertexId v : t) used[v] = 1;
    parts.unite(t[1], t[0]);
    parts.unite(t[2], t[0]);
  }
  for (std::size_t v = 0; v < n; ++v)
    if (!used[v])
      throw MeshError(context + "vertex " + std::to_string(v) +
                      " belongs to no triangle; remove unreferenced vertices first");
  for (std::size_t v = 1; v < n; ++v)
    if (parts.find(v) != parts.find(0))
      throw MeshError(context + "vertex " + std::to_string(v) +
                      " is not connected to vertex 0: the surface has several components, so some "
                      "geodesic distances would be infinite; keep one component");
}

}  // namespace

GeodesicSolver::~GeodesicSolver() = default;

MeshGeodesicSolver::MeshGeodesicSolver(const TriangleMesh& mesh, GeodesicMethod method)
    : mesh_(&mesh), method_(method) {
  check_mesh(mesh, method);
  switch (method) {
    case GeodesicMethod::heat:
      backend_ = detail::make_heat_backend(mesh);
      break;
    case GeodesicMethod::exact:
      backend_ = detail::make_exact_backend(mesh);
      break;
    case GeodesicMethod::dijkstra:
      backend_ = detail::make_dijkstra_backend(mesh);
      break;
  }
  if (!backend_) throw Error("MeshGeodesicSolver: unknown geodesic method " + std::to_string(static_cast<int>(method)));
}

MeshGeodesicSolver::~MeshGeodesicSolver() = default;
MeshGeodesicSolver::MeshGeodesicSolver(MeshGeodesicSolver&&) noexcept = default;
MeshGeodesicSolver& MeshGeodesicSolver::operator=(MeshGeodesicSolver&&) noexcept = default;

std::vector<double> MeshGeodesicSolver::distances_from(const std::vector<VertexId>& sources) const {
  if (!backend_) throw Error("MeshGeodesicSolver::distances_from: the solver was moved from");
  if (sources.empty())
    throw Error(detail::geodesic_context(*mesh_, method_) + "distances_from() needs at least one source vertex");
  std::vector<VertexId> unique(sources);
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  if (unique.back() >= mesh_->vertex_count())
    throw Error(detail::geodesic_context(*mesh_, method_) + "source vertex " + std::to_string(unique.back()) +
                " is out of range (the mesh has " + std::to_string(mesh_->vertex_count()) + " vertices)");
  std::lock_guard<std::mutex> lock(backend_->mutex);
  return backend_->distances(unique);
}

std::vector<VertexId> farthest_point_samples(const GeodesicSolver& solver, std::size_t k,
                                             std::vector<std::vector<double>>* distances_out) {
  const TriangleMesh& mesh = solver.mesh();
  const std::size_t n = mesh.vertex_count();
  if (distances_out) distances_out->clear();
  std::vector<VertexId> samples;
  if (k == 0 || n == 0) return samples;

  const Vec3 center = surface_barycenter(mesh);
  VertexId next = 0;
  double best = -1;
  for (std::size_t v = 0; v < n; ++v) {
    const double d = distance(mesh.vertices[v], center);
    if (d > best) {
      best = d;
      next = static_cast<VertexId>(v);
    }
  }

  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  while (samples.size() < std::min(k, n)) {
    samples.push_back(next);
    std::vector<double> g = solver.distances_from(next);
    for (std::size_t v = 0; v < n; ++v) nearest[v] = std::min(nearest[v], g[v]);
    nearest[next] = 0;  // the heat method is only approximately 0 at its source
    if (distances_out) distances_out->push_back(std::move(g));
    best = 0;
    for (std::size_t v = 0; v < n; ++v)
      if (nearest[v] > best) {
        best = nearest[v];
        next = static_cast<VertexId>(v);
      }
    if (!(best > 0)) break;  // every vertex is a sample
  }
  return samples;
}

std::unique_ptr<GeodesicSolver> make_geodesic_solver(const TriangleMesh& mesh, GeodesicMethod method) {
  return std::make_unique<MeshGeodesicSolver>(mesh, method);
}

std::shared_ptr<const GeodesicSolver> shared_geodesic_solver(const MeshContext& context, const TriangleMesh& mesh,
                                                             GeodesicMethod method) {
  return context.shared<GeodesicSolver>(std::string("sfx.geodesic-solver/") + to_string(method),
                                        [&] { return make_geodesic_solver(mesh, method); });
}

ScalarField integral_geodesic_distance(const TriangleMesh& mesh, std::size_t samples, GeodesicMethod method) {
  if (samples == 0) throw ConfigError("integral geodesic distance: 'samples' must be at least 1 (got 0)");
  return integral_geodesic_distance(MeshGeodesicSolver(mesh, method), samples);
}

ScalarField integral_geodesic_distance(const GeodesicSolver& solver, std::size_t samples) {
  if (samples == 0) throw ConfigError("integral geodesic distance: 'samples' must be at least 1 (got 0)");
  const TriangleMesh& mesh = solver.mesh();
  std::vector<std::vector<double>> g;
  const std::vector<VertexId> basis = farthest_point_samples(solver, samples, &g);
  const std::size_t n = mesh.vertex_count();

  // Geodesic Voronoi cells: each vertex's area goes to its nearest sample (ties: first sample).
  const std::vector<double> area = vertex_areas(mesh);
  std::vector<double> cell_area(basis.size(), 0.0);
  for (std::size_t v = 0; v < n; ++v) {
    std::size_t owner = 0;
    for (std::size_t i = 1; i < basis.size(); ++i)
      if (g[i][v] < g[owner][v]) owner = i;
    cell_area[owner] += area[v];
  }

  ScalarField f;
  f.values.assign(n, 0.0);
  for (std::size_t i = 0; i < basis.size(); ++i)
    for (std::size_t v = 0; v < n; ++v) f.values[v] += g[i][v] * cell_area[i];

  // A spread within the discretization's own error is a constant field: rescaled to [0, 1] it
  // would turn noise into levels and graph nodes, different in every pose. On a sphere, where f3
  // is constant, the 48-sample estimate varies by 0.6% of its largest value; the least varied
  // SHREC 2007 mesh (334, a bearing) spreads 12.6%. Below 2% counts as constant.
  const auto [lo, hi] = std::minmax_element(f.values.begin(), f.values.end());
  const double min = *lo, range = *hi - *lo;
  const bool constant = !(range > kIntegralGeodesicConstantSpread * std::max(std::abs(*lo), std::abs(*hi)));
  for (double& x : f.values) x = constant ? 0.0 : (x - min) / range;
  return f;
}

}  // namespace sfx
