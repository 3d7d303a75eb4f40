// Shared helpers for the skeletal-graph codec tests: bit-exact comparison, an independent check
// of structural validity, the container written from the documented layout (to forge payloads
// with a valid checksum), and φ of every built-in measuring plugin.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <sfx/mesh.hpp>
#include <sfx/plugin.hpp>
#include <sfx/scalar_field.hpp>
#include <sfx/skeletal_graph.hpp>

namespace sfx_codec_test {

// The first difference between the graphs (doubles compared by their bits), or "" if none.
std::string first_difference(const sfx::SkeletalGraph& a, const sfx::SkeletalGraph& b);

// What is structurally wrong with `g` for a mesh of `mesh_vertex_count` vertices, or "" if nothing:
// ids and levels in range, finite values, increasing levels, mesh vertices unique, arcs and
// boundaries consistent. Written from skeletal_graph.hpp, not from the codec.
std::string structural_problem(const sfx::SkeletalGraph& g, std::size_t mesh_vertex_count);

// The container of graph_codec.hpp: payload (uncompressed) of an encoding, and an encoding
// rebuilt around a payload with a correct checksum (stored uncompressed, or zlib-compressed).
std::string payload_of(const std::string& encoded);
std::string seal(const std::string& payload, bool compress = false);
bool is_compressed(const std::string& encoded);

// zlib level 1 size of `bytes` (what the encoder compares against).
std::size_t deflated_size(const std::string& bytes);

// φ of every built-in measuring plugin (default parameters) on `graph`, by plugin name. Share one
// `context` (sfx::LazyMeshContext) between calls on the same mesh: the bounding box is costly.
std::vector<std::pair<std::string, std::vector<double>>> all_measures(const sfx::TriangleMesh& mesh,
                                                                      const sfx::ScalarField& f,
                                                                      const sfx::SkeletalGraph& graph,
                                                                      const sfx::MeshContext* context);

// Little-endian access to a byte string, for editing payloads at known offsets.
std::uint32_t get_u32(const std::string& s, std::size_t at);
void set_u32(std::string& s, std::size_t at, std::uint32_t v);
void set_u64(std::string& s, std::size_t at, std::uint64_t v);
void set_f64(std::string& s, std::size_t at, double v);

}  // namespace sfx_codec_test
