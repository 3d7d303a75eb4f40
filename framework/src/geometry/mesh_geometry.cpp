// Per-mesh areas, barycenter and vertex adjacency (plain loops; no CGAL needed).
#include <sfx/geometry/mesh_geometry.hpp>

#include <algorithm>
#include <string>

#include <sfx/error.hpp>

namespace sfx {
namespace {

void check_indices(const TriangleMesh& mesh, const char* what) {
  const std::size_t n = mesh.vertices.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (VertexId v : mesh.triangles[f])
      if (v >= n)
        throw MeshError(std::string(what) + ": " + (mesh.source.empty() ? "mesh" : mesh.source) + ": face " +
                        std::to_string(f) + " refers to vertex " + std::to_string(v) + " but the mesh has only " +
                        std::to_string(n) + " vertices");
}

double face_area(const TriangleMesh& mesh, const Triangle& t) {
  return triangle_area(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
}

}  // namespace

double surface_area(const TriangleMesh& mesh) {
  check_indices(mesh, "surface_area");
  double total = 0;
  for (const Triangle& t : mesh.triangles) total += face_area(mesh, t);
  return total;
}

Vec3 surface_barycenter(const TriangleMesh& mesh) {
  check_indices(mesh, "surface_barycenter");
  Vec3 sum;
  double total = 0;
  for (const Triangle& t : mesh.triangles) {
    const double a = face_area(mesh, t);
    sum += (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) * (a / 3.0);
    total += a;
  }
  if (!(total > 0))
    throw MeshError("surface_barycenter: " + (mesh.source.empty() ? std::string("mesh") : mesh.source) +
                    ": the surface has zero area, so its barycenter is undefined");
  return sum / total;
}

std::vector<double> vertex_areas(const TriangleMesh& mesh) {
  check_indices(mesh, "vertex_areas");
  std::vector<double> areas(mesh.vertices.size(), 0.0);
  for (const Triangle& t : mesh.triangles) {
    const double third = face_area(mesh, t) / 3.0;
    for (VertexId v : t) areas[v] += third;
  }
  return areas;
}

VertexAdjacency vertex_adjacency(const TriangleMesh& mesh) {
  check_indices(mesh, "vertex_adjacency");
  const std::size_t n = mesh.vertices.size();
  // Each triangle gives every corner two neighbours; fill with duplicates, then sort+unique per row.
  std::vector<std::size_t> start(n + 1, 0);
  for (const Triangle& t : mesh.triangles)
    for (VertexId v : t) start[v + 1] += 2;
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<VertexId> raw(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const VertexId v = t[k];
      raw[fill[v]++] = t[(k + 1) % 3];
      raw[fill[v]++] = t[(k + 2) % 3];
    }

  VertexAdjacency adj;
  adj.offsets.assign(n + 1, 0);
  adj.neighbors.reserve(raw.size() / 2);
  for (std::size_t v = 0; v < n; ++v) {
    auto first = raw.begin() + static_cast<std::ptrdiff_t>(start[v]);
    auto last = raw.begin() + static_cast<std::ptrdiff_t>(start[v + 1]);
    std::sort(first, last);
    last = std::unique(first, last);
    for (auto it = first; it != last; ++it)
      if (*it != v) adj.neighbors.push_back(*it);  // a repeated index would make v its own neighbour
    adj.offsets[v + 1] = adj.neighbors.size();
  }
  adj.lengths.resize(adj.neighbors.size());
  for (std::size_t v = 0; v < n; ++v)
    for (std::size_t k = adj.offsets[v]; k < adj.offsets[v + 1]; ++k)
      adj.lengths[k] = distance(mesh.vertices[v], mesh.vertices[adj.neighbors[k]]);
  return adj;
}

}  // namespace sfx
