// Internal: the exact partition of a triangle mesh by the level sets of a PL vertex field.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <sfx/mesh.hpp>
#include <sfx/skeletal_graph.hpp>

namespace sfx::detail {

// Undirected edges of a closed 2-manifold, each with its two faces.
struct MeshEdges {
  std::vector<std::array<VertexId, 2>> ends;  // a < b
  std::vector<std::array<FaceId, 2>> faces;
  std::vector<std::array<std::uint32_t, 3>> face_edges;  // edge of (t[i], t[(i+1)%3])
};

// Throws sfx::MeshError (naming mesh.source and the element) unless every face has three distinct
// valid vertex indices and every edge lies in exactly two faces.
MeshEdges build_mesh_edges(const TriangleMesh& mesh);

// What face_regions needs to locate pieces after the fact.
struct PieceIndex {
  std::vector<std::uint32_t> vertex_interval;  // I(v) = #levels <= f(v)
  std::vector<std::uint32_t> face_first;       // lowest interval met by face t
  std::vector<std::uint32_t> piece_offset;     // pieces of face t: [offset[t], offset[t+1])
  std::vector<NodeId> piece_node;

  NodeId node(FaceId t, std::uint32_t interval) const {
    return piece_node[piece_offset[t] + (interval - face_first[t])];
  }
};

// The graph for fixed, strictly increasing levels (no refinement, no warnings). Nodes are ordered
// by (interval, first piece), arcs by (level, first crossing). `f_min`/`f_max` are stored as given.
SkeletalGraph partition_by_levels(const TriangleMesh& mesh, const MeshEdges& edges, const std::vector<double>& f,
                                  double f_min, double f_max, const std::vector<double>& levels,
                                  PieceIndex* index = nullptr);

}  // namespace sfx::detail
