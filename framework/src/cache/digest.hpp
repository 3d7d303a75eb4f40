// The two 64-bit hashes behind cache_key() and the per-entry checksum. Their output is part of the
// on-disk format: changing either orphans (cache_key) or invalidates (checksum) existing caches.
#pragma once

#include <cstdint>
#include <string_view>

namespace sfx::cache_detail {

// FNV-1a over the bytes, continuing from `state` (start with kFnvOffset), without finalization.
constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ULL;
std::uint64_t fnv1a_64(std::string_view bytes, std::uint64_t state = kFnvOffset);

// Word-wise multiply-rotate hash of the bytes (length mixed in), seeded, with final avalanche.
std::uint64_t mix_hash_64(std::string_view bytes, std::uint64_t seed);

// Bijective avalanche step (every input bit affects every output bit with probability ~1/2).
std::uint64_t avalanche_64(std::uint64_t x);

// Checksum stored beside each cache value; binds the value to its kind and key.
std::uint64_t entry_checksum(std::string_view kind, std::string_view key, std::string_view value);

}  // namespace sfx::cache_detail
