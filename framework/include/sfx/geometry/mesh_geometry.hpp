// Per-mesh geometric quantities shared by several plugins.
#pragma once

#include <vector>

#include <sfx/geometry.hpp>
#include <sfx/mesh.hpp>

namespace sfx {

double surface_area(const TriangleMesh& mesh);

// Area-weighted barycenter of the surface (centroids of the triangles weighted by their area).
Vec3 surface_barycenter(const TriangleMesh& mesh);

// One third of the area of the triangles incident to each vertex (barycentric vertex areas).
std::vector<double> vertex_areas(const TriangleMesh& mesh);

// The mesh's vertex-vertex adjacency in CSR form (neighbours sorted), and edge lengths.
struct VertexAdjacency {
  std::vector<std::size_t> offsets;  // size vertex_count + 1
  std::vector<VertexId> neighbors;
  std::vector<double> lengths;  // lengths[k] = |v - neighbors[k]|
};
VertexAdjacency vertex_adjacency(const TriangleMesh& mesh);

}  // namespace sfx
