// Internal: XXH3 digests (libxxhash) for cache keys, content hashes and cache checksums. Their
// values are part of sfx's on-disk formats: the cache schema version names them.
#pragma once

#include <cstdint>
#include <memory>
#include <new>
#include <string>
#include <string_view>

#include <xxhash.h>

namespace sfx::detail {

// XXH3-128 (seed 0) as 32 lowercase hex digits of its canonical big-endian form: what
// `xxh128sum` prints for the same bytes.
inline std::string xxh3_128_hex(std::string_view bytes) {
  XXH128_canonical_t canonical;
  XXH128_canonicalFromHash(&canonical, XXH3_128bits(bytes.data(), bytes.size()));
  static const char* const kHex = "0123456789abcdef";
  std::string out(2 * sizeof canonical.digest, '0');
  for (std::size_t i = 0; i < sizeof canonical.digest; ++i) {
    out[2 * i] = kHex[canonical.digest[i] >> 4];
    out[2 * i + 1] = kHex[canonical.digest[i] & 0xf];
  }
  return out;
}

// XXH3-64 over pieces fed one after another (the value without copying it beside its key).
// The state lives on the heap: its layout is private to the library version.
class Xxh3Stream64 {
 public:
  explicit Xxh3Stream64(std::uint64_t seed) : state_(XXH3_createState()) {
    if (!state_) throw std::bad_alloc();
    XXH3_64bits_reset_withSeed(state_.get(), seed);
  }
  void update(std::string_view bytes) { XXH3_64bits_update(state_.get(), bytes.data(), bytes.size()); }
  std::uint64_t digest() const { return XXH3_64bits_digest(state_.get()); }

 private:
  struct Free {
    void operator()(XXH3_state_t* s) const { XXH3_freeState(s); }
  };
  std::unique_ptr<XXH3_state_t, Free> state_;
};

}  // namespace sfx::detail
