// A skeletal graph as bytes, for the descriptor cache: rebuilding G^f needs the mesh and f, a
// cached graph lets a run that only changes measuring functions skip both.
#pragma once

#include <cstddef>
#include <string>

#include <sfx/skeletal_graph.hpp>

namespace sfx {

// Binary form, little-endian, version 1 (doubles as their IEEE-754 bits, so bit-exact):
//   offset 0  4 bytes  magic "SFXG"
//          4  u16      format version (1)
//          6  u16      flags: bit 0 set = the payload is a zlib stream; other bits 0
//          8  u64      payload size P (uncompressed)
//         16  u64      stored size S (= P when not compressed)
//         24  S bytes  payload
//     24 + S  u32      CRC-32 (zlib polynomial) of every byte before it
// Payload:
//   f64 f_min, f64 f_max, i32 refinement_rounds, u32 L levels, u32 N nodes, u32 A arcs, u32 W warnings
//   L × f64 level
//   A × { u32 level, u32 lower, u32 upper, f64 length, 3 f64 barycenter, u32 K, K × 3 f64 polyline }
//   N × { u32 interval, f64 area, 3 f64 barycenter, f64 f_mean, f64 f_min, f64 f_max, i32 euler,
//         i32 genus, u32 M, M × u32 mesh vertex, u32 B, B × u32 arc, u32 V vertices, u32 R, R × run }
//   W × { u32 length, bytes }
// run: u32 source, u32 count (>= 1), then either (source = 0xFFFFFFFF) count × 3 f64 literal
// vertices, or u32 start: the vertices are points start .. start+count-1 of arc `source`'s
// polyline. A region's contour points are its arcs' polyline points, so copies drop about a third
// of a built graph; all copies together produce at most twice the number of polyline points.
// The payload is stored zlib-compressed (level 1) only when that saves at least a quarter of it:
// inflating costs about as much as decoding (about 3 ms per MB), and most graphs, being doubles,
// shrink by less. Deflating is tried only if three 16 KB windows of the payload, centred at 1/4,
// 1/2 and 3/4 of it (the whole payload when it is at most 48 KB), each deflated alone, shrink by at
// least a fifth in all: deflating a whole graph costs ten times more than encoding it.
// Throws DataError if the graph would not decode (see below), e.g. a non-finite value.
std::string encode_skeletal_graph(const SkeletalGraph& graph);

// Decodes and validates the binary form for a mesh of `mesh_vertex_count` vertices. Throws
// DataError saying what is wrong: truncated or trailing bytes, bad magic, unknown version or
// flags, checksum mismatch, a payload that does not inflate to its declared size, a count larger
// than the remaining bytes can hold (so a corrupt count never causes a large allocation), an
// index out of range (level, node, arc, mesh vertex >= mesh_vertex_count), a mesh vertex in two
// places, a non-finite value, levels not strictly increasing, or arcs and boundaries that
// disagree (check_skeletal_graph).
SkeletalGraph decode_skeletal_graph(const std::string& bytes, std::size_t mesh_vertex_count);

}  // namespace sfx
