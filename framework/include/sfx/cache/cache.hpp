// Persistent descriptor cache: opaque byte strings (serialized skeletal graphs, size functions)
// keyed by (kind, key), stored in one SQLite file in WAL mode. The caller serializes; the cache
// only guarantees that what comes back is exactly what was put.
#pragma once

#include <cstddef>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sfx {

// Receives one human-readable line per problem the cache recovers from (a corrupt entry).
using CacheWarningSink = std::function<void(const std::string& message)>;

// Durability: every put/put_many is one committed transaction (WAL, synchronous=NORMAL), so a
// process killed at any moment loses at most the transaction in flight; a power loss may also
// lose the last few commits, never corrupt older ones.
// Integrity: each value is stored with a 64-bit checksum (XXH3-64) over (kind, key, value) and verified on
// every read; an entry that fails is treated as missing (get returns nullopt) and reported once
// per entry through the warning sink. A later put of the same entry replaces it.
// Threads: one object may be shared by any number of threads. Each call borrows an SQLite
// connection from an internal pool (so reads run in parallel on WAL snapshots); writers of one
// object are serialized by a mutex, writers of other objects or processes wait on SQLite's lock
// (busy timeout 30 s). The object must outlive every call in flight. Do not use an object across
// fork(): a child process opens its own.
class DescriptorCache {
 public:
  // 1: FNV-1a/multiply-rotate keys and checksums; 2: XXH3 (cache_key, file_content_hash, checksums).
  static constexpr int kSchemaVersion = 2;

  // Opens `path`, creating the file and schema if the file is absent or empty. A cache of an older
  // schema version is emptied and rebuilt, said once through `warnings` (its entries are never
  // read). Throws DataError naming the file if it cannot be opened or created, is not an SQLite
  // database, is an SQLite database that is not an sfx cache (left untouched), or is an sfx cache
  // of a newer (or never written) schema version, also left untouched. `warnings` defaults to
  // printing "sfx: warning: ..." on stderr.
  explicit DescriptorCache(const std::string& path, CacheWarningSink warnings = {});
  ~DescriptorCache();
  DescriptorCache(const DescriptorCache&) = delete;
  DescriptorCache& operator=(const DescriptorCache&) = delete;

  // The stored value, or nullopt if absent or corrupt.
  std::optional<std::string> get(const std::string& kind, const std::string& key) const;
  // Insert or replace, committed before returning.
  void put(const std::string& kind, const std::string& key, const std::string& value);
  // All entries in one transaction: after a crash either all of them are present or none.
  // A key repeated in `entries` keeps its last value.
  void put_many(const std::string& kind, const std::vector<std::pair<std::string, std::string>>& entries);
  // Number of stored entries of `kind` (rows, not verified against their checksums).
  std::size_t count(const std::string& kind) const;

  const std::string& path() const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// A stable 128-bit digest (32 lowercase hex digits) of the parts: each part is length-prefixed, so
// {"ab", "c"}, {"a", "bc"} and {"abc"} differ. XXH3-128 of the parts, each after its length as 8
// little-endian bytes, in canonical (big-endian) hex; the result does not depend on the platform,
// compiler or process, so it can name cache entries on disk.
std::string cache_key(std::initializer_list<std::string> parts);
// The same for a list built at run time.
std::string cache_key(const std::vector<std::string>& parts);

}  // namespace sfx
