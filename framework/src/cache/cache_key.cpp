#include <sfx/cache.hpp>

#include <string_view>

#include "digest.hpp"

namespace sfx {
namespace cache_detail {
namespace {

constexpr std::uint64_t kFnvPrime = 0x100000001b3ULL;
constexpr std::uint64_t kM1 = 0x9e3779b97f4a7c15ULL;
constexpr std::uint64_t kM2 = 0xc2b2ae3d27d4eb4fULL;
constexpr std::uint64_t kM3 = 0x165667b19e3779f9ULL;

std::uint64_t rotl(std::uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }

// Little-endian regardless of the host, so digests agree across platforms.
std::uint64_t load_le(const unsigned char* p, std::size_t n) {
  std::uint64_t w = 0;
  for (std::size_t i = 0; i < n; ++i) w |= std::uint64_t(p[i]) << (8 * i);
  return w;
}

std::uint64_t scramble(std::uint64_t w) { return rotl(w * kM2, 31) * kM1; }

// 8-byte little-endian length: the separator that makes a join of parts unambiguous.
void append_length(std::string& out, std::uint64_t n) {
  for (int i = 0; i < 8; ++i) out.push_back(char((n >> (8 * i)) & 0xff));
}

}  // namespace

std::uint64_t fnv1a_64(std::string_view bytes, std::uint64_t state) {
  for (unsigned char c : bytes) state = (state ^ c) * kFnvPrime;
  return state;
}

std::uint64_t avalanche_64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

std::uint64_t mix_hash_64(std::string_view bytes, std::uint64_t seed) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t n = bytes.size();
  std::uint64_t h = seed ^ (std::uint64_t(n) * kM3);
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    h ^= scramble(load_le(p + i, 8));
    h = rotl(h, 27) * kM1 + kM3;
  }
  if (i < n) {
    h ^= scramble(load_le(p + i, n - i));
    h = rotl(h, 23) * kM2 + kM1;
  }
  return avalanche_64(h);
}

std::uint64_t entry_checksum(std::string_view kind, std::string_view key, std::string_view value) {
  std::string head;
  head.reserve(16 + kind.size() + key.size());
  append_length(head, kind.size());
  head.append(kind);
  append_length(head, key.size());
  head.append(key);
  return mix_hash_64(value, mix_hash_64(head, kM1));
}

}  // namespace cache_detail

namespace {

template <class Range>
std::string digest_of(const Range& parts) {
  std::string encoded;
  for (const std::string& part : parts) {
    cache_detail::append_length(encoded, part.size());
    encoded.append(part);
  }
  const std::uint64_t a = cache_detail::avalanche_64(cache_detail::fnv1a_64(encoded));
  const std::uint64_t b = cache_detail::mix_hash_64(encoded, 0x5346582d6b657931ULL);  // "SFX-key1"
  static const char* const kHex = "0123456789abcdef";
  std::string out(32, '0');
  for (int i = 0; i < 16; ++i) {
    out[15 - i] = kHex[(a >> (4 * i)) & 0xf];
    out[31 - i] = kHex[(b >> (4 * i)) & 0xf];
  }
  return out;
}

}  // namespace

std::string cache_key(std::initializer_list<std::string> parts) { return digest_of(parts); }
std::string cache_key(const std::vector<std::string>& parts) { return digest_of(parts); }

}  // namespace sfx
