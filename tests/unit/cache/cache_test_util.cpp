#include "cache_test_util.hpp"

#include <sqlite3.h>

#include <fstream>
#include <stdexcept>

namespace sfx_cache_test {

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

namespace {

struct Db {
  sqlite3* db = nullptr;
  explicit Db(const std::string& path) {
    if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK)
      throw std::runtime_error("sqlite open " + path + ": " + sqlite3_errmsg(db));
    sqlite3_busy_timeout(db, 10000);
  }
  ~Db() { sqlite3_close_v2(db); }
};

template <class F>
void query(const std::string& path, const std::string& sql, F on_first_column) {
  Db d(path);
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(d.db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
    throw std::runtime_error("sqlite prepare '" + sql + "': " + sqlite3_errmsg(d.db));
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_ROW) on_first_column(s);
  sqlite3_finalize(s);
  if (rc != SQLITE_ROW) throw std::runtime_error("sqlite '" + sql + "' returned no row: " + sqlite3_errmsg(d.db));
}

}  // namespace

void sql_exec(const std::string& db_path, const std::string& sql) {
  Db d(db_path);
  char* err = nullptr;
  if (sqlite3_exec(d.db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string m = err ? err : "?";
    sqlite3_free(err);
    throw std::runtime_error("sqlite '" + sql + "': " + m);
  }
}

std::int64_t sql_int(const std::string& db_path, const std::string& sql) {
  std::int64_t v = 0;
  query(db_path, sql, [&](sqlite3_stmt* s) { v = sqlite3_column_int64(s, 0); });
  return v;
}

std::string sql_text(const std::string& db_path, const std::string& sql) {
  std::string v;
  query(db_path, sql, [&](sqlite3_stmt* s) {
    const auto* t = sqlite3_column_text(s, 0);
    v = t ? reinterpret_cast<const char*>(t) : "";
  });
  return v;
}

std::string test_value(std::uint64_t seed, std::size_t size) {
  std::string v(size, '\0');
  std::uint64_t x = seed * 0x9e3779b97f4a7c15ULL + 0x2545f4914f6cdd1dULL;
  for (std::size_t i = 0; i < size; ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    v[i] = static_cast<char>((x >> 24) ^ i);
  }
  return v;
}

}  // namespace sfx_cache_test
