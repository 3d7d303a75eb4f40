// Size functions as files: a text form interchangeable with GUDHI/Hera diagram files, and a
// compact, versioned binary form for descriptors and caches.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <sfx/size_function.hpp>

namespace sfx {

// Text form: one "birth death" pair per line, cornerpoints first then cornerlines ("x inf"),
// each entry repeated `multiplicity` times; numbers in shortest round-trip form. This is the
// format hera's bottleneck_dist/wasserstein_dist and GUDHI's read_persistence_intervals_in_
// dimension read. Throws DataError above kMaxDiagramTextLines lines.
constexpr std::uint64_t kMaxDiagramTextLines = std::uint64_t{1} << 24;
std::string to_diagram_text(const SizeFunction& sf);

// Parses the text form. Accepted: '#' comments (whole line or trailing), blank lines, any
// whitespace between the two numbers, "inf"/"+inf"/"infinity" (any case) as the death of a
// cornerline, and points on the diagonal (birth == death, dropped: they count for nothing).
// The result is canonical. Throws DataError "<source_name>:<line>: ..." on anything else
// (not two numbers, NaN, death < birth, infinite or -inf birth).
SizeFunction parse_diagram_text(const std::string& text, const std::string& source_name);

// Binary forms. Both start with the magic "SFXD" and a little-endian u16 version, store the
// canonical form (sorted, distinct, multiplicity >= 1, x < y finite) and end with the CRC-32
// (zlib polynomial) of every byte before it.
//
// Version 1 (DescriptorEncoding::exact, the cache's form), fixed-width fields:
//   offset 0  4 bytes  magic "SFXD"
//          4  u16      format version (1)
//          6  u16      flags (0)
//          8  u32      number of cornerpoint entries P
//         12  u32      number of cornerline entries L
//         16  P × { f64 x, f64 y, u32 multiplicity }   (20 bytes each)
//            L × { f64 x, u32 multiplicity }           (12 bytes each)
//            u32 CRC-32
// 20 + 20 P + 12 L bytes: about 0.4 KB for a size function of 20 cornerpoints.
//
// Version 2 (compact_exact, compact_single), counts and multiplicities as unsigned LEB128
// varints (shortest form only), values in binary64 or binary32 as the flags say:
//   offset 0  4 bytes  magic "SFXD"
//          4  u16      format version (2)
//          6  u16      flags: bit 0 set = values are IEEE binary32, clear = binary64
//          8  varint P, varint L
//            P × { value x, value y, varint multiplicity }
//            L × { value x, varint multiplicity }
//            u32 CRC-32
// With binary32, a cornerpoint takes 9 bytes (usually): 14 + 9 P + 5 L bytes, under 1 KB up to
// 110 cornerpoints. compact_exact is lossless (14 + 17 P + 9 L bytes).
enum class DescriptorEncoding {
  exact,           // version 1, binary64: lossless
  compact_exact,   // version 2, binary64: lossless
  compact_single,  // version 2, binary32: every value rounded to the nearest float (see below)
};

// compact_single rounds each value v to the nearest binary32, an error of at most 2^-24 |v|.
// Rounding is monotone (x < y gives x' <= y'); points that land on the diagonal are dropped and
// points that land on each other merge. By the stability of size functions, the matching
// distance (and the Hausdorff distance) between a size function and its compact_single form is
// at most compact_single_error_bound(sf) = 2^-24 max |v|: 6e-8 of the largest value, far below
// the differences retrieval ranks. If some nonzero value has no normal binary32 neighbour
// (|v| < 1.2e-38 or > 3.4e38) the whole descriptor is stored in binary64 instead (lossless,
// bound 0).
std::string encode_size_function(const SizeFunction& sf, DescriptorEncoding encoding = DescriptorEncoding::exact);
double compact_single_error_bound(const SizeFunction& sf);

// Decodes either version, validating everything (magic, version, flags, exact length, CRC —
// checked before the body in version 2, so damage reads "checksum mismatch" —, varints in shortest form, finite values,
// x < y, canonical order, multiplicities >= 1). Throws DataError saying what is wrong (truncated, wrong magic, newer
// version, corrupt checksum, ...). If `encoding` is given it receives the encoding found, so that re-encoding with it
// gives the same bytes.
SizeFunction decode_size_function(const std::string& bytes, DescriptorEncoding* encoding = nullptr);

// Files. Reading detects the form from the content: the binary magic "SFXD" (either version),
// else the text form. Errors name the file (empty file, unreadable, and every decoding error).
// `encoding`, when given, receives the binary encoding found, or nullopt for a text file.
SizeFunction read_size_function_file(const std::string& path, std::optional<DescriptorEncoding>* encoding = nullptr);
bool is_binary_descriptor(const std::string& bytes);
// Writes atomically (temporary file + rename): the text form, or a binary one.
void write_size_function_text_file(const std::string& path, const SizeFunction& sf);
void write_size_function_file(const std::string& path, const SizeFunction& sf, DescriptorEncoding encoding);

}  // namespace sfx
