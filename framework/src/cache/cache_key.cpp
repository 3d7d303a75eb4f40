#include <sfx/cache/cache.hpp>

#include <string_view>

#include "core/byte_order.hpp"
#include "core/xxh3.hpp"
#include "digest.hpp"

namespace sfx {
namespace cache_detail {

void append_length(std::string& out, std::uint64_t n) { detail::append_le(out, n, 8); }

std::uint64_t entry_checksum(std::string_view kind, std::string_view key, std::string_view value) {
  std::string head;
  head.reserve(16 + kind.size() + key.size());
  append_length(head, kind.size());
  head.append(kind);
  append_length(head, key.size());
  head.append(key);
  detail::Xxh3Stream64 h(0x5346582d63686b32ULL);  // "SFX-chk2"
  h.update(head);
  h.update(value);
  return h.digest();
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
  return detail::xxh3_128_hex(encoded);
}

}  // namespace

std::string cache_key(std::initializer_list<std::string> parts) { return digest_of(parts); }
std::string cache_key(const std::vector<std::string>& parts) { return digest_of(parts); }

}  // namespace sfx
