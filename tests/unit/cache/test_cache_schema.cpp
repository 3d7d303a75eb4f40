// A cache written by an older schema (version 1: FNV-1a/multiply-rotate keys and checksums) is
// announced once, emptied and rebuilt: none of its entries is ever returned.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <sfx/cache/cache.hpp>
#include <sfx/error.hpp>

#include "cache_test_util.hpp"

using sfx::DescriptorCache;
using sfx_cache_test::sql_exec;
using sfx_cache_test::sql_int;
using sfx_cache_test::sql_text;
using sfx_cache_test::TempDir;
using sfx_cache_test::test_value;

namespace {

// The checksum schema version 1 stored beside each value (the multiply-rotate hash of the
// length-prefixed kind and key, seeding the same hash of the value), so that the old file below
// is exactly what that version wrote, valid entries included.
std::uint64_t rotl(std::uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }
constexpr std::uint64_t kM1 = 0x9e3779b97f4a7c15ULL, kM2 = 0xc2b2ae3d27d4eb4fULL, kM3 = 0x165667b19e3779f9ULL;
std::uint64_t v1_mix(const std::string& b, std::uint64_t seed) {
  auto word = [&](std::size_t at, std::size_t n) {
    std::uint64_t w = 0;
    for (std::size_t i = 0; i < n; ++i) w |= std::uint64_t(static_cast<unsigned char>(b[at + i])) << (8 * i);
    return rotl(w * kM2, 31) * kM1;
  };
  std::uint64_t h = seed ^ (std::uint64_t(b.size()) * kM3);
  std::size_t i = 0;
  for (; i + 8 <= b.size(); i += 8) h = rotl(h ^ word(i, 8), 27) * kM1 + kM3;
  if (i < b.size()) h = rotl(h ^ word(i, b.size() - i), 23) * kM2 + kM1;
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  return h ^ (h >> 31);
}
std::int64_t v1_checksum(const std::string& kind, const std::string& key, const std::string& value) {
  std::string head;
  for (const std::string* s : {&kind, &key}) {
    for (int i = 0; i < 8; ++i) head.push_back(static_cast<char>((s->size() >> (8 * i)) & 0xff));
    head += *s;
  }
  const std::uint64_t u = v1_mix(value, v1_mix(head, kM1));
  std::int64_t stored;
  std::memcpy(&stored, &u, sizeof stored);
  return stored;
}

std::string hex(const std::string& bytes) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) out += {kHex[c >> 4], kHex[c & 0xf]};
  return out;
}

// What schema version 1 wrote: its table, the sfx application id, user_version 1, WAL, entries.
void write_v1_cache(const std::string& path, const std::vector<std::pair<std::string, std::string>>& entries) {
  std::string sql =
      "PRAGMA journal_mode=WAL; BEGIN;"
      "CREATE TABLE IF NOT EXISTS entries (kind TEXT NOT NULL, key TEXT NOT NULL, value BLOB NOT NULL,"
      " checksum INTEGER NOT NULL, PRIMARY KEY (kind, key));"
      "PRAGMA application_id=" +
      std::to_string(0x53465843) + "; PRAGMA user_version=1;";
  for (const auto& [key, value] : entries)
    sql += "INSERT INTO entries VALUES ('size-function', '" + key + "', x'" + hex(value) + "', " +
           std::to_string(v1_checksum("size-function", key, value)) + ");";
  sql_exec(path, sql + "COMMIT;");
}

struct Messages {
  std::vector<std::string> lines;
  sfx::CacheWarningSink sink() {
    return [this](const std::string& m) { lines.push_back(m); };
  }
};

}  // namespace

TEST_CASE("a cache of the older schema is announced, emptied and rebuilt, never read", "[cache][schema]") {
  REQUIRE(DescriptorCache::kSchemaVersion == 2);
  TempDir dir;
  const std::string path = dir.file("cache.sqlite");
  std::vector<std::pair<std::string, std::string>> old;
  for (int i = 0; i < 5; ++i)
    old.emplace_back("e85aed5dccb855069eb0b08057f1582" + std::to_string(i), test_value(i, 40 + i));
  write_v1_cache(path, old);
  REQUIRE(sql_int(path, "SELECT count(*) FROM entries") == 5);
  REQUIRE(sql_int(path, "PRAGMA user_version") == 1);

  Messages messages;
  {
    DescriptorCache cache(path, messages.sink());
    REQUIRE(messages.lines.size() == 1);
    const std::string& m = messages.lines[0];
    INFO(m);
    CHECK_THAT(m, Catch::Contains(path));
    CHECK_THAT(m, Catch::Contains("made by an older sfx (cache schema version 1, this build uses version 2"));
    CHECK_THAT(m, Catch::Contains("its 5 entries are discarded and the cache is rebuilt"));
    // Not one old entry comes back, not even as a corrupt one (which would warn).
    CHECK(cache.count("size-function") == 0);
    for (const auto& [key, value] : old) CHECK_FALSE(cache.get("size-function", key).has_value());
    CHECK(messages.lines.size() == 1);
    cache.put("size-function", old[0].first, "recomputed");
    CHECK(cache.get("size-function", old[0].first) == std::string("recomputed"));
  }
  CHECK(sql_int(path, "PRAGMA user_version") == DescriptorCache::kSchemaVersion);
  CHECK(sql_int(path, "PRAGMA application_id") == 0x53465843);
  CHECK(sql_text(path, "PRAGMA journal_mode") == "wal");

  // Rebuilt once: opening it again says nothing and keeps what the rebuilt cache holds.
  Messages again;
  DescriptorCache reopened(path, again.sink());
  CHECK(again.lines.empty());
  CHECK(reopened.count("size-function") == 1);
  CHECK(reopened.get("size-function", old[0].first) == std::string("recomputed"));
}

TEST_CASE("an empty cache of the older schema is rebuilt too, and other tables of it are dropped", "[cache][schema]") {
  TempDir dir;
  const std::string path = dir.file("cache.sqlite");
  write_v1_cache(path, {});
  sql_exec(path, "CREATE TABLE \"odd \"\"name\"\" \" (x)");  // a table an old version might have had
  Messages messages;
  DescriptorCache cache(path, messages.sink());
  REQUIRE(messages.lines.size() == 1);
  CHECK_THAT(messages.lines[0], Catch::Contains("its 0 entries are discarded"));
  CHECK(sql_int(path, "SELECT count(*) FROM sqlite_master WHERE type = 'table'") == 1);
  cache.put("graph", "k", "v");
  CHECK(cache.get("graph", "k") == std::string("v"));
}
