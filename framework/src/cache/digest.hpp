// The per-entry checksum of the descriptor cache. Its value is part of the on-disk format: changing
// it invalidates existing caches, so it goes with a new DescriptorCache::kSchemaVersion.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace sfx::cache_detail {

// 8-byte little-endian length: the separator that makes a join of parts unambiguous.
void append_length(std::string& out, std::uint64_t n);

// Checksum stored beside each cache value; binds the value to its kind and key (XXH3-64 of the
// length-prefixed kind and key, then the value).
std::uint64_t entry_checksum(std::string_view kind, std::string_view key, std::string_view value);

}  // namespace sfx::cache_detail
