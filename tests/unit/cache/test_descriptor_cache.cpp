// DescriptorCache: storage semantics, file identity and schema checks, checksum verification on
// read, and correctness under concurrent threads and cache objects.
#include <catch2/catch.hpp>

#include <atomic>
#include <filesystem>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <sfx/cache/cache.hpp>
#include <sfx/error.hpp>

#include "cache_test_util.hpp"

using sfx::DescriptorCache;
using sfx_cache_test::read_bytes;
using sfx_cache_test::sql_exec;
using sfx_cache_test::sql_int;
using sfx_cache_test::sql_text;
using sfx_cache_test::TempDir;
using sfx_cache_test::test_value;
using sfx_cache_test::write_bytes;

namespace {

// Collects the warnings a cache reports.
struct Warnings {
  std::mutex mutex;
  std::vector<std::string> lines;
  sfx::CacheWarningSink sink() {
    return [this](const std::string& m) {
      std::lock_guard<std::mutex> lock(mutex);
      lines.push_back(m);
    };
  }
};

// Thread-safe failure log: Catch2 assertions must stay on the main thread.
struct Failures {
  std::mutex mutex;
  std::vector<std::string> lines;
  void add(const std::string& m) {
    std::lock_guard<std::mutex> lock(mutex);
    if (lines.size() < 20) lines.push_back(m);
  }
};

std::string key_of(int thread, int i) { return "t" + std::to_string(thread) + "-" + std::to_string(i); }
std::string value_of(int thread, int i) {
  return test_value(static_cast<std::uint64_t>(thread) * 100003 + i, static_cast<std::size_t>((i * 397) % 3001));
}

// Expects `f` to throw DataError whose message mentions every one of `needles`.
template <class F>
void require_data_error(F f, const std::vector<std::string>& needles) {
  try {
    f();
    FAIL("no DataError thrown");
  } catch (const sfx::DataError& e) {
    const std::string what = e.what();
    INFO(what);
    for (const auto& n : needles) CHECK(what.find(n) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("cache stores, replaces and separates entries by kind", "[cache]") {
  TempDir dir;
  const std::string path = dir.file("c.sqlite");
  Warnings warnings;
  DescriptorCache cache(path, warnings.sink());
  CHECK(cache.path() == path);

  CHECK_FALSE(cache.get("graph", "a").has_value());
  CHECK(cache.count("graph") == 0);

  const std::string binary = test_value(1, 5000);
  REQUIRE(binary.find('\0') != std::string::npos);
  const std::string big = test_value(2, 3u << 20);  // spans many overflow pages
  cache.put("graph", "a", binary);
  cache.put("graph", "empty", "");
  cache.put("graph", "big", big);
  cache.put("size_function", "a", "other kind, same key");
  cache.put("graph", std::string("nul\0key", 7), "key with a NUL");

  CHECK(cache.get("graph", "a") == binary);
  CHECK(cache.get("graph", "empty") == std::string());
  CHECK(cache.get("graph", "big") == big);
  CHECK(cache.get("size_function", "a") == std::string("other kind, same key"));
  CHECK(cache.get("graph", std::string("nul\0key", 7)) == std::string("key with a NUL"));
  CHECK_FALSE(cache.get("graph", "nul").has_value());
  CHECK_FALSE(cache.get("size_function", "empty").has_value());
  CHECK(cache.count("graph") == 4);
  CHECK(cache.count("size_function") == 1);
  CHECK(cache.count("nothing") == 0);

  cache.put("graph", "a", "replaced");
  CHECK(cache.get("graph", "a") == std::string("replaced"));
  CHECK(cache.count("graph") == 4);

  cache.put_many("graph", {{"m1", "one"}, {"m2", "two"}, {"m1", "one again"}, {"a", "batch"}});
  CHECK(cache.get("graph", "m1") == std::string("one again"));  // the last duplicate wins
  CHECK(cache.get("graph", "m2") == std::string("two"));
  CHECK(cache.get("graph", "a") == std::string("batch"));
  CHECK(cache.count("graph") == 6);
  cache.put_many("graph", {});
  CHECK(cache.count("graph") == 6);
  CHECK(warnings.lines.empty());
}

TEST_CASE("cache file persists, is in WAL mode and carries the sfx id and schema version", "[cache]") {
  TempDir dir;
  const std::string path = dir.file("persist.sqlite");
  {
    DescriptorCache cache(path);
    for (int i = 0; i < 50; ++i) cache.put("k", key_of(0, i), value_of(0, i));
    CHECK(sql_text(path, "PRAGMA journal_mode") == "wal");
  }
  // A clean close checkpoints the log into the main file.
  CHECK_FALSE(std::filesystem::exists(path + "-wal"));
  CHECK(sql_int(path, "PRAGMA application_id") == 0x53465843);
  CHECK(sql_int(path, "PRAGMA user_version") == DescriptorCache::kSchemaVersion);
  CHECK(sql_text(path, "PRAGMA journal_mode") == "wal");  // persistent in the file

  DescriptorCache reopened(path);
  CHECK(reopened.count("k") == 50);
  for (int i = 0; i < 50; ++i) CHECK(reopened.get("k", key_of(0, i)) == value_of(0, i));
}

TEST_CASE("an empty file becomes a cache", "[cache]") {
  TempDir dir;
  const std::string path = dir.file("empty.sqlite");
  write_bytes(path, "");
  DescriptorCache cache(path);
  cache.put("k", "x", "y");
  CHECK(cache.get("k", "x") == std::string("y"));
}

TEST_CASE("a file that is not an SQLite database is refused and left untouched", "[cache][errors]") {
  TempDir dir;
  const std::string path = dir.file("mesh.off");
  std::string off = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  while (off.size() < 2000) off += "# padding to more than one SQLite header\n";
  write_bytes(path, off);
  require_data_error([&] { DescriptorCache cache(path); }, {path, "not an SQLite database", "untouched"});
  CHECK(read_bytes(path) == off);
  CHECK_FALSE(std::filesystem::exists(path + "-wal"));
  CHECK_FALSE(std::filesystem::exists(path + "-shm"));

  const std::string tiny = dir.file("tiny.txt");
  write_bytes(tiny, "hello\n");
  require_data_error([&] { DescriptorCache cache(tiny); }, {tiny, "not an SQLite database"});
  CHECK(read_bytes(tiny) == "hello\n");
}

TEST_CASE("an SQLite database of another program is refused and left untouched", "[cache][errors]") {
  TempDir dir;
  const std::string path = dir.file("other.db");
  sql_exec(path, "CREATE TABLE people (name TEXT); INSERT INTO people VALUES ('ada');");
  const std::string before = read_bytes(path);
  require_data_error([&] { DescriptorCache cache(path); }, {path, "not an sfx descriptor cache", "untouched"});
  CHECK(read_bytes(path) == before);
  CHECK(sql_text(path, "PRAGMA journal_mode") == "delete");  // not switched to WAL
}

TEST_CASE("a cache of a newer or never written schema version is refused, naming both versions", "[cache][errors]") {
  TempDir dir;
  const std::string path = dir.file("future.sqlite");
  { DescriptorCache cache(path); }
  sql_exec(path, "PRAGMA user_version = 7");
  const std::string before = read_bytes(path);
  require_data_error([&] { DescriptorCache cache(path); },
                     {path, "schema version 7", "reads version 2", "made by a newer sfx", "delete"});
  CHECK(read_bytes(path) == before);  // left to the newer sfx
  sql_exec(path, "PRAGMA user_version = 0");
  require_data_error([&] { DescriptorCache cache(path); }, {path, "schema version 0"});
}

TEST_CASE("a cache whose table was dropped is reported as damaged", "[cache][errors]") {
  TempDir dir;
  const std::string path = dir.file("damaged.sqlite");
  { DescriptorCache cache(path); }
  sql_exec(path, "DROP TABLE entries");
  require_data_error([&] { DescriptorCache cache(path); }, {path, "damaged", "no such table"});
}

TEST_CASE("paths that cannot hold a cache give a clear error", "[cache][errors]") {
  TempDir dir;
  const std::string missing_dir = dir.file("no/such/dir/c.sqlite");
  require_data_error([&] { DescriptorCache cache(missing_dir); }, {missing_dir, "directory"});
  const std::string a_dir = dir.path();
  require_data_error([&] { DescriptorCache cache(a_dir); }, {a_dir});
}

TEST_CASE("a value corrupted on disk is treated as missing and reported once", "[cache][integrity]") {
  TempDir dir;
  const std::string path = dir.file("corrupt.sqlite");
  const std::string marker = "SFX-CORRUPTION-MARKER:";
  const std::string victim = marker + test_value(7, 300);
  {
    DescriptorCache cache(path);
    for (int i = 0; i < 20; ++i) cache.put("k", key_of(1, i), value_of(1, i));
    cache.put("k", "victim", victim);
  }
  REQUIRE_FALSE(std::filesystem::exists(path + "-wal"));
  std::string bytes = read_bytes(path);
  const auto at = bytes.find(marker);
  REQUIRE(at != std::string::npos);
  REQUIRE(bytes.find(marker, at + 1) == std::string::npos);
  bytes[at + marker.size() + 100] ^= 0x10;  // one bit, inside the value: SQLite itself cannot notice
  write_bytes(path, bytes);
  REQUIRE(sql_text(path, "PRAGMA integrity_check") == "ok");

  Warnings warnings;
  DescriptorCache cache(path, warnings.sink());
  CHECK_FALSE(cache.get("k", "victim").has_value());
  CHECK_FALSE(cache.get("k", "victim").has_value());
  CHECK_FALSE(cache.get("k", "victim").has_value());
  REQUIRE(warnings.lines.size() == 1);
  CHECK(warnings.lines[0].find(path) != std::string::npos);
  CHECK(warnings.lines[0].find("victim") != std::string::npos);
  CHECK(warnings.lines[0].find("checksum") != std::string::npos);
  for (int i = 0; i < 20; ++i) CHECK(cache.get("k", key_of(1, i)) == value_of(1, i));

  cache.put("k", "victim", victim);  // recomputed and replaced
  CHECK(cache.get("k", "victim") == victim);
  CHECK(warnings.lines.size() == 1);
}

TEST_CASE("the checksum binds a value to its kind and key", "[cache][integrity]") {
  TempDir dir;
  const std::string path = dir.file("swap.sqlite");
  {
    DescriptorCache cache(path);
    cache.put("k", "a", "value of a");
    cache.put("k", "b", "value of b");
    cache.put("other", "a", "value of other a");
  }
  // Move b's value together with its (valid) checksum under key a, and relabel a kind.
  sql_exec(path,
           "UPDATE entries SET value = (SELECT value FROM entries WHERE kind = 'k' AND key = 'b'),"
           " checksum = (SELECT checksum FROM entries WHERE kind = 'k' AND key = 'b')"
           " WHERE kind = 'k' AND key = 'a';"
           "UPDATE entries SET kind = 'renamed' WHERE kind = 'other';");
  Warnings warnings;
  DescriptorCache cache(path, warnings.sink());
  CHECK_FALSE(cache.get("k", "a").has_value());
  CHECK(cache.get("k", "b") == std::string("value of b"));
  CHECK_FALSE(cache.get("renamed", "a").has_value());
  CHECK(warnings.lines.size() == 2);
}

TEST_CASE("threads sharing one cache see every committed entry", "[cache][threads]") {
  TempDir dir;
  const std::string path = dir.file("threads.sqlite");
  Warnings warnings;
  DescriptorCache cache(path, warnings.sink());
  const int threads = 8, per_thread = 300;
  std::vector<std::atomic<int>> committed(threads);
  for (auto& c : committed) c = 0;
  Failures failures;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      std::mt19937 rng(t);
      try {
        for (int i = 0; i < per_thread;) {
          if (i % 10 == 0 && i + 10 <= per_thread) {
            std::vector<std::pair<std::string, std::string>> batch;
            for (int j = i; j < i + 10; ++j) batch.emplace_back(key_of(t, j), value_of(t, j));
            cache.put_many("k", batch);
            i += 10;
          } else {
            cache.put("k", key_of(t, i), value_of(t, i));
            ++i;
          }
          committed[t] = i;
          // Read back what another thread has already committed.
          const int u = static_cast<int>(rng() % threads);
          const int done = committed[u].load();
          if (done > 0) {
            const int j = static_cast<int>(rng() % done);
            const auto got = cache.get("k", key_of(u, j));
            if (got != value_of(u, j)) failures.add("committed entry " + key_of(u, j) + " read back wrong/missing");
          }
          const auto own = cache.get("k", key_of(t, i - 1));
          if (own != value_of(t, i - 1)) failures.add("own entry " + key_of(t, i - 1) + " read back wrong/missing");
        }
      } catch (const std::exception& e) {
        failures.add(std::string("thread threw: ") + e.what());
      }
    });
  }
  for (auto& th : pool) th.join();
  for (const auto& f : failures.lines) UNSCOPED_INFO(f);
  CHECK(failures.lines.empty());
  CHECK(cache.count("k") == static_cast<std::size_t>(threads * per_thread));
  for (int t = 0; t < threads; ++t)
    for (int i = 0; i < per_thread; ++i) REQUIRE(cache.get("k", key_of(t, i)) == value_of(t, i));
  CHECK(warnings.lines.empty());
}

TEST_CASE("separate cache objects on one file write concurrently without losing entries", "[cache][threads]") {
  TempDir dir;
  const std::string path = dir.file("objects.sqlite");
  const int objects = 3, per_object = 200;
  Failures failures;
  std::vector<std::thread> pool;
  // Every object is opened at the same time on a file that does not exist yet.
  for (int o = 0; o < objects; ++o) {
    pool.emplace_back([&, o] {
      try {
        DescriptorCache cache(path);
        for (int i = 0; i < per_object; ++i) {
          if (i % 50 == 0) {
            std::vector<std::pair<std::string, std::string>> batch;
            for (int j = 0; j < 20; ++j) batch.emplace_back(key_of(o, 1000 + i + j), value_of(o, 1000 + i + j));
            cache.put_many("k", batch);
          }
          cache.put("k", key_of(o, i), value_of(o, i));
        }
      } catch (const std::exception& e) {
        failures.add(std::string("object threw: ") + e.what());
      }
    });
  }
  for (auto& th : pool) th.join();
  for (const auto& f : failures.lines) UNSCOPED_INFO(f);
  REQUIRE(failures.lines.empty());
  DescriptorCache cache(path);
  CHECK(cache.count("k") == static_cast<std::size_t>(objects * (per_object + 4 * 20)));
  for (int o = 0; o < objects; ++o) {
    for (int i = 0; i < per_object; ++i) REQUIRE(cache.get("k", key_of(o, i)) == value_of(o, i));
    for (int i = 0; i < per_object; i += 50)
      for (int j = 0; j < 20; ++j) REQUIRE(cache.get("k", key_of(o, 1000 + i + j)) == value_of(o, 1000 + i + j));
  }
}

TEST_CASE("readers never observe part of a put_many", "[cache][threads]") {
  TempDir dir;
  DescriptorCache cache(dir.file("batches.sqlite"));
  const int batches = 40, batch_size = 50;
  std::atomic<bool> done{false};
  Failures failures;
  std::vector<std::thread> readers;
  std::atomic<long> observations{0};
  for (int r = 0; r < 3; ++r) {
    readers.emplace_back([&] {
      std::size_t last = 0;
      try {
        while (!done) {
          const std::size_t n = cache.count("batch");
          if (n % batch_size != 0) failures.add("count " + std::to_string(n) + " is not a whole number of batches");
          if (n < last) failures.add("count went down from " + std::to_string(last) + " to " + std::to_string(n));
          last = n;
          ++observations;
        }
      } catch (const std::exception& e) {
        failures.add(std::string("reader threw: ") + e.what());
      }
    });
  }
  for (int b = 0; b < batches; ++b) {
    std::vector<std::pair<std::string, std::string>> batch;
    for (int j = 0; j < batch_size; ++j) batch.emplace_back(key_of(b, j), value_of(b, j));
    cache.put_many("batch", batch);
  }
  done = true;
  for (auto& th : readers) th.join();
  for (const auto& f : failures.lines) UNSCOPED_INFO(f);
  CHECK(failures.lines.empty());
  CHECK(observations > 0);
  CHECK(cache.count("batch") == static_cast<std::size_t>(batches * batch_size));
}
