// Internal: little-endian fields of sfx's binary formats (size-function and skeletal-graph
// descriptors, cache keys, binary STL), the same bytes whatever the host's byte order.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

namespace sfx::detail {

// The `n` (1..8) bytes at `p` as a little-endian unsigned number.
inline std::uint64_t load_le(const unsigned char* p, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t(p[i]) << (8 * i);
  return v;
}
inline std::uint64_t load_le(const char* p, int n) { return load_le(reinterpret_cast<const unsigned char*>(p), n); }

inline std::uint32_t load_le32(const char* p) { return static_cast<std::uint32_t>(load_le(p, 4)); }
inline std::uint32_t load_le32(const unsigned char* p) { return static_cast<std::uint32_t>(load_le(p, 4)); }

// The low `n` bytes of `v`, least significant first, at `p`.
inline void store_le(char* p, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) p[i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

inline void append_le(std::string& out, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

// IEEE 754 values travel as their bit patterns.
inline std::uint64_t bits_of(double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, sizeof v);
  return v;
}
inline std::uint32_t bits_of(float f) {
  std::uint32_t v;
  std::memcpy(&v, &f, sizeof v);
  return v;
}
inline double double_from_bits(std::uint64_t v) {
  double d;
  std::memcpy(&d, &v, sizeof d);
  return d;
}
inline float float_from_bits(std::uint32_t v) {
  float f;
  std::memcpy(&f, &v, sizeof f);
  return f;
}

}  // namespace sfx::detail
