// libFuzzer target: the diagram text parser (GUDHI/Hera format), plus the round trips that must
// be exact: parse -> to_diagram_text -> parse, and encode -> decode of the binary forms
// (compact binary32: idempotent and within its error bound).
// Inputs starting with the binary magic "SFXD" go through the strict decoder instead, twice: as
// they are (the checksum almost always rejects them) and with the trailing CRC-32 recomputed, so
// that the fuzzer reaches the checks behind it; what decodes must re-encode to the same bytes.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <zlib.h>

#include <sfx/error.hpp>
#include <sfx/persistence/diagram_io.hpp>

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_diagram: %s\n%s\n", what, detail.c_str());
  std::abort();
}

// Through volatile: GCC 12.2 -O2 can fold double -> float -> double away (see diagram_io.cpp).
double nearest_float(double v) {
  volatile float f = static_cast<float>(v);
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  if (input.compare(0, 4, "SFXD") == 0) {
    std::string fixed = input;
    if (fixed.size() >= 8) {
      const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(fixed.data()), static_cast<uInt>(fixed.size() - 4));
      for (int i = 0; i < 4; ++i) fixed[fixed.size() - 4 + i] = static_cast<char>((crc >> (8 * i)) & 0xFF);
    }
    for (const std::string* bytes : {&input, static_cast<const std::string*>(&fixed)}) {
      try {
        sfx::DescriptorEncoding encoding = sfx::DescriptorEncoding::exact;
        const sfx::SizeFunction sf = sfx::decode_size_function(*bytes, &encoding);
        if (sfx::encode_size_function(sf, encoding) != *bytes) fail("a decoded descriptor re-encodes differently", "");
      } catch (const sfx::Error&) {
      }
    }
    return 0;
  }
  sfx::SizeFunction sf;
  try {
    sf = sfx::parse_diagram_text(input, "fuzz");
  } catch (const sfx::Error&) {
    return 0;
  }
  std::size_t entries = 0;
  for (const auto& p : sf.cornerpoints) entries += p.multiplicity;
  for (const auto& l : sf.cornerlines) entries += l.multiplicity;
  if (entries > size) fail("more entries than the input has bytes", std::to_string(entries));
  const std::string text = sfx::to_diagram_text(sf);
  sfx::SizeFunction again;
  try {
    again = sfx::parse_diagram_text(text, "fuzz (written back)");
  } catch (const sfx::Error& e) {
    fail("the written text does not parse", std::string(e.what()) + "\n" + text);
  }
  if (!(again == sf)) fail("parse -> write -> parse changed the size function", text);
  try {
    if (!(sfx::decode_size_function(sfx::encode_size_function(sf)) == sf)) fail("binary round trip differs", text);
    if (!(sfx::decode_size_function(sfx::encode_size_function(sf, sfx::DescriptorEncoding::compact_exact)) == sf))
      fail("compact binary64 round trip differs", text);
    // compact_single: idempotent, and within its error bound of the original: every point's and
    // every cornerline's rounded image is within the bound and present (points on the diagonal go).
    const std::string single = sfx::encode_size_function(sf, sfx::DescriptorEncoding::compact_single);
    sfx::DescriptorEncoding stored = sfx::DescriptorEncoding::exact;
    const sfx::SizeFunction rounded = sfx::decode_size_function(single, &stored);
    if (stored == sfx::DescriptorEncoding::compact_exact && !(rounded == sf))
      fail("compact binary32 fell back to binary64 but lost information", text);
    if (sfx::encode_size_function(rounded, sfx::DescriptorEncoding::compact_single) != single)
      fail("compact binary32 encoding is not idempotent", text);
    const double bound = sfx::compact_single_error_bound(sf);
    if (rounded.cornerpoints.size() > sf.cornerpoints.size()) fail("compact binary32 added cornerpoints", text);
    if (rounded.cornerlines.size() > sf.cornerlines.size()) fail("compact binary32 added cornerlines", text);
    if (stored == sfx::DescriptorEncoding::compact_single) {
      // Each entry's image: within the bound, and present (points landing on the diagonal go).
      const auto by_xy = [](const sfx::Cornerpoint& a, const sfx::Cornerpoint& b) {
        return a.x < b.x || (a.x == b.x && a.y < b.y);
      };
      for (const auto& p : sf.cornerpoints) {
        const double x = nearest_float(p.x), y = nearest_float(p.y);
        if (std::abs(x - p.x) > bound || std::abs(y - p.y) > bound)
          fail("a compact binary32 point moved beyond the bound", text);
        if (x < y && !std::binary_search(rounded.cornerpoints.begin(), rounded.cornerpoints.end(),
                                         sfx::Cornerpoint{x, y, 1}, by_xy))
          fail("a compact binary32 point vanished off the diagonal", text);
      }
      const auto by_x = [](const sfx::Cornerline& a, const sfx::Cornerline& b) { return a.x < b.x; };
      for (const auto& l : sf.cornerlines) {
        const double x = nearest_float(l.x);
        if (std::abs(x - l.x) > bound) fail("a compact binary32 cornerline moved beyond the bound", text);
        if (!std::binary_search(rounded.cornerlines.begin(), rounded.cornerlines.end(), sfx::Cornerline{x, 1}, by_x))
          fail("a compact binary32 cornerline vanished", text);
      }
    }
  } catch (const sfx::Error& e) {
    fail("binary round trip threw", e.what());
  }
  return 0;
}
