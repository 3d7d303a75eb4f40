// Size functions as files: a text form interchangeable with GUDHI/Hera diagram files, and a
// compact, versioned binary form for descriptors and caches.
#pragma once

#include <string>

#include <sfx/size_function.hpp>

namespace sfx {

// Text form: one "birth death" pair per line, cornerpoints first then cornerlines ("x inf"),
// each entry repeated `multiplicity` times; numbers in shortest round-trip form. This is the
// format hera's bottleneck_dist/wasserstein_dist and GUDHI's read_persistence_intervals_in_
// dimension read.
std::string to_diagram_text(const SizeFunction& sf);

// Parses the text form. Accepted: '#' comments (whole line or trailing), blank lines, any
// whitespace between the two numbers, "inf"/"+inf"/"infinity" (any case) as the death of a
// cornerline, and points on the diagonal (birth == death, dropped: they count for nothing).
// The result is canonical. Throws DataError "<source_name>:<line>: ..." on anything else
// (not two numbers, NaN, death < birth, infinite or -inf birth).
SizeFunction parse_diagram_text(const std::string& text, const std::string& source_name);

// Binary form, little-endian, version 1:
//   offset 0  4 bytes  magic "SFXD"
//          4  u16      format version (1)
//          6  u16      flags (0)
//          8  u32      number of cornerpoint entries P
//         12  u32      number of cornerline entries L
//         16  P × { f64 x, f64 y, u32 multiplicity }   (20 bytes each)
//            L × { f64 x, u32 multiplicity }           (12 bytes each)
//            u32 CRC-32 (zlib polynomial) of every byte before it
// 20 + 20 P + 12 L bytes: about 0.4 KB for a size function of 20 cornerpoints. The entries are
// the canonical form (sorted, distinct, multiplicity >= 1, x < y finite).
std::string encode_size_function(const SizeFunction& sf);

// Decodes the binary form, validating everything (magic, version, flags, exact length, CRC,
// finite values, x < y, canonical order, multiplicities >= 1). Throws DataError saying what is
// wrong (truncated, wrong magic, newer version, corrupt checksum, ...).
SizeFunction decode_size_function(const std::string& bytes);

}  // namespace sfx
