#include <sfx/cache/cache.hpp>

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <sfx/error.hpp>

#include "digest.hpp"

namespace sfx {
namespace {

constexpr int kApplicationId = 0x53465843;  // "SFXC" in the SQLite header: marks an sfx cache
constexpr int kBusyTimeoutMs = 30000;

const char* const kCreateSchema =
    "CREATE TABLE IF NOT EXISTS entries ("
    " kind TEXT NOT NULL,"
    " key TEXT NOT NULL,"
    " value BLOB NOT NULL,"
    " checksum INTEGER NOT NULL,"
    " PRIMARY KEY (kind, key));";

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::int64_t to_stored(std::uint64_t u) {
  std::int64_t s;
  std::memcpy(&s, &u, sizeof s);
  return s;
}

// One SQLite connection with its prepared statements; used by one thread at a time.
struct Connection {
  sqlite3* db = nullptr;
  sqlite3_stmt* get = nullptr;
  sqlite3_stmt* put = nullptr;
  sqlite3_stmt* count = nullptr;
  sqlite3_stmt* begin = nullptr;
  sqlite3_stmt* commit = nullptr;
  sqlite3_stmt* rollback = nullptr;

  Connection() = default;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection() {
    for (sqlite3_stmt* s : {get, put, count, begin, commit, rollback}) sqlite3_finalize(s);
    sqlite3_close_v2(db);  // the last connection checkpoints the WAL into the main file
  }
};

// Resets a statement on scope exit so that it never holds a read snapshot or stale bindings.
class StatementScope {
 public:
  explicit StatementScope(sqlite3_stmt* s) : s_(s) {}
  ~StatementScope() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  StatementScope(const StatementScope&) = delete;
  StatementScope& operator=(const StatementScope&) = delete;

 private:
  sqlite3_stmt* s_;
};

// SQLite skips the busy handler where waiting could deadlock (e.g. a connection holding a read
// lock that needs the exclusive lock to switch a fresh file to WAL while another process creates
// it). Setup statements are idempotent, so they are simply retried until the busy timeout.
template <class Attempt>
int retry_while_busy(Attempt attempt) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kBusyTimeoutMs);
  std::chrono::milliseconds pause(1);
  for (;;) {
    const int rc = attempt();
    if ((rc & 0xff) != SQLITE_BUSY || std::chrono::steady_clock::now() >= deadline) return rc;
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::milliseconds(50));
  }
}

bool is_corruption(int rc) { return (rc & 0xff) == SQLITE_CORRUPT || (rc & 0xff) == SQLITE_NOTADB; }

}  // namespace

class DescriptorCache::Impl {
 public:
  Impl(const std::string& path, CacheWarningSink warnings) : path_(path), warnings_(std::move(warnings)) {
    if (!warnings_) warnings_ = [](const std::string& m) { std::cerr << "sfx: warning: " << m << "\n"; };
    if (!sqlite3_threadsafe())
      throw Error("descriptor cache " + quoted(path_) + ": the SQLite library was built without thread support");
    idle_.push_back(open_connection(true));
  }

  // A pooled connection, returned to the pool when the lease ends.
  class Lease {
   public:
    explicit Lease(Impl& impl) : impl_(impl), c_(impl.take()) {}
    ~Lease() { impl_.give_back(std::move(c_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Connection& operator*() { return *c_; }
    Connection* operator->() { return c_.get(); }

   private:
    Impl& impl_;
    std::unique_ptr<Connection> c_;
  };

  std::optional<std::string> get(const std::string& kind, const std::string& key) {
    Lease c(*this);
    StatementScope scope(c->get);
    bind_text(*c, c->get, 1, kind);
    bind_text(*c, c->get, 2, key);
    const int rc = sqlite3_step(c->get);
    if (rc == SQLITE_DONE) return std::nullopt;
    if (rc == SQLITE_ROW) {
      const bool is_blob = sqlite3_column_type(c->get, 0) == SQLITE_BLOB;  // before any conversion
      const auto* data = static_cast<const char*>(sqlite3_column_blob(c->get, 0));
      const auto size = static_cast<std::size_t>(sqlite3_column_bytes(c->get, 0));
      std::string value = data ? std::string(data, size) : std::string();
      const std::int64_t stored = sqlite3_column_int64(c->get, 1);
      if (!is_blob || stored != to_stored(cache_detail::entry_checksum(kind, key, value))) {
        report_corrupt(kind, key, "fails its checksum (" + std::to_string(size) + " bytes stored)");
        return std::nullopt;
      }
      return value;
    }
    if (is_corruption(rc)) {
      report_corrupt(kind, key,
                     "lies on a corrupt database page (" + std::string(sqlite3_errmsg(c->db)) +
                         "; delete the file to rebuild the cache)");
      return std::nullopt;
    }
    fail(*c, rc, "reading " + describe(kind, key));
  }

  void put(const std::string& kind, const std::string& key, const std::string& value) {
    // Writers of this object queue here rather than spinning in SQLite's busy handler.
    std::lock_guard<std::mutex> writing(write_mutex_);
    Lease c(*this);
    insert(*c, kind, key, value);  // one statement in autocommit mode: its own transaction
    forget_reported(kind, key);
  }

  void put_many(const std::string& kind, const std::vector<std::pair<std::string, std::string>>& entries) {
    std::lock_guard<std::mutex> writing(write_mutex_);
    Lease c(*this);
    step_or_fail(*c, c->begin, "starting a transaction");
    try {
      for (const auto& [key, value] : entries) insert(*c, kind, key, value);
      step_or_fail(*c, c->commit, "committing " + std::to_string(entries.size()) + " entries of kind " + quoted(kind));
    } catch (...) {
      rollback(*c);
      throw;
    }
    for (const auto& entry : entries) forget_reported(kind, entry.first);
  }

  std::size_t count(const std::string& kind) {
    Lease c(*this);
    StatementScope scope(c->count);
    bind_text(*c, c->count, 1, kind);
    const int rc = sqlite3_step(c->count);
    if (rc != SQLITE_ROW) fail(*c, rc, "counting entries of kind " + quoted(kind));
    return static_cast<std::size_t>(sqlite3_column_int64(c->count, 0));
  }

  const std::string path_;

 private:
  std::unique_ptr<Connection> take() {
    {
      std::lock_guard<std::mutex> lock(pool_mutex_);
      if (!idle_.empty()) {
        auto c = std::move(idle_.back());
        idle_.pop_back();
        return c;
      }
    }
    return open_connection(false);
  }

  void give_back(std::unique_ptr<Connection> c) {
    if (!c) return;
    if (!sqlite3_get_autocommit(c->db)) rollback(*c);  // never pool a connection inside a transaction
    std::lock_guard<std::mutex> lock(pool_mutex_);
    idle_.push_back(std::move(c));
  }

  std::unique_ptr<Connection> open_connection(bool first) {
    auto c = std::make_unique<Connection>();
    const int rc = sqlite3_open_v2(path_.c_str(), &c->db,
                                   SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
    if (rc != SQLITE_OK)
      throw DataError("descriptor cache " + quoted(path_) + ": cannot open or create the file (" +
                      (c->db ? sqlite3_errmsg(c->db) : sqlite3_errstr(rc)) +
                      "); check that its directory exists and is writable, or use another cache path (with sfx run: "
                      "another --out, or --no-cache)");
    sqlite3_extended_result_codes(c->db, 1);
    sqlite3_busy_timeout(c->db, kBusyTimeoutMs);
    if (first) check_or_create_schema(*c);
    exec(*c, "PRAGMA synchronous=NORMAL", "setting synchronous=NORMAL");
    prepare(*c, &c->get, "SELECT value, checksum FROM entries WHERE kind = ?1 AND key = ?2");
    prepare(*c, &c->put, "INSERT OR REPLACE INTO entries (kind, key, value, checksum) VALUES (?1, ?2, ?3, ?4)");
    prepare(*c, &c->count, "SELECT count(*) FROM entries WHERE kind = ?1");
    prepare(*c, &c->begin, "BEGIN IMMEDIATE");
    prepare(*c, &c->commit, "COMMIT");
    prepare(*c, &c->rollback, "ROLLBACK");
    return c;
  }

  // Identify the file before writing anything to it: a foreign file must be left untouched.
  // Fresh = no schema objects and a zero header (also what a creator killed mid-way leaves,
  // since the schema is created in one transaction). Stale = an sfx cache written by an older
  // schema (other keys and checksums): its entries can never be read again, so it is rebuilt.
  enum class Identity { fresh, cache, stale };

  Identity identify(Connection& c, std::int64_t* found_version = nullptr) {
    // One statement, hence one snapshot: a creator committing in between must not be seen half.
    std::int64_t app = 0, version = 0, objects = 0;
    query_ints(c,
               "SELECT (SELECT application_id FROM pragma_application_id),"
               " (SELECT user_version FROM pragma_user_version), (SELECT count(*) FROM sqlite_master)",
               {&app, &version, &objects});
    if (found_version) *found_version = version;
    if (app == kApplicationId) {
      if (version == DescriptorCache::kSchemaVersion) return Identity::cache;
      if (version >= 1 && version < DescriptorCache::kSchemaVersion) return Identity::stale;
      // A newer sfx's cache is left to it; version 0 or below was never written by sfx.
      throw DataError("descriptor cache " + quoted(path_) + " has schema version " + std::to_string(version) +
                      " but this build of sfx reads version " + std::to_string(DescriptorCache::kSchemaVersion) +
                      (version > DescriptorCache::kSchemaVersion ? " (it was made by a newer sfx)" : "") +
                      "; delete the file (it is only a cache) or use another cache path (with sfx run: another --out, "
                      "or --no-cache)");
    }
    if (app == 0 && version == 0 && objects == 0) return Identity::fresh;
    std::ostringstream m;
    m << "descriptor cache " << quoted(path_) << " is an SQLite database but not an sfx descriptor cache "
      << "(application_id " << app << ", expected " << kApplicationId << "; " << objects
      << " schema objects); it was left untouched: use another cache path (with sfx run: another --out, or --no-cache)";
    throw DataError(m.str());
  }

  // WAL is a property of the file (persistent), so the first connection sets it once. SQLite
  // silently keeps the old mode where WAL is impossible (no shared memory, e.g. some network file
  // systems), hence the check of the answer.
  void use_wal(Connection& c) {
    const std::string mode = query_text(c, "PRAGMA journal_mode=WAL");
    if (mode != "wal")
      throw DataError("descriptor cache " + quoted(path_) + ": cannot switch to WAL mode (journal mode stays " +
                      quoted(mode) + "); put the cache on a local file system");
  }

  void check_or_create_schema(Connection& c) {
    const Identity identity = identify(c);
    use_wal(c);
    if (identity == Identity::cache) return;
    std::string rebuilt;  // reported once committed
    exec(c, "BEGIN IMMEDIATE", "starting the schema transaction");
    try {
      // Again under the write lock: another process may have created or rebuilt it meanwhile.
      std::int64_t old_version = 0;
      const Identity now = identify(c, &old_version);
      if (now == Identity::stale) rebuilt = discard_stale_schema(c, old_version);
      if (now != Identity::cache) {
        exec(c, kCreateSchema, "creating the schema");
        exec(c, "PRAGMA application_id=" + std::to_string(kApplicationId), "writing the application id");
        exec(c, "PRAGMA user_version=" + std::to_string(DescriptorCache::kSchemaVersion), "writing the schema version");
      }
      exec(c, "COMMIT", "committing the schema");
    } catch (...) {
      sqlite3_exec(c.db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
    if (rebuilt.empty()) return;
    // Best effort: gives the old entries' pages back to the file system (a reader elsewhere may
    // hold it off; the free pages are then reused as the cache refills).
    sqlite3_exec(c.db, "VACUUM", nullptr, nullptr, nullptr);
    warnings_(rebuilt);
  }

  // Drops every table of an older schema (inside the caller's transaction) and says so. Its
  // entries are never read: their keys and checksums were computed differently.
  std::string discard_stale_schema(Connection& c, std::int64_t old_version) {
    std::int64_t entries = -1;
    query_row(c, "SELECT count(*) FROM entries", [&](sqlite3_stmt* s) { entries = sqlite3_column_int64(s, 0); });
    std::vector<std::string> tables;
    {
      sqlite3_stmt* s = nullptr;
      int rc = sqlite3_prepare_v2(
          c.db, "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'", -1, &s, nullptr);
      if (rc == SQLITE_OK)
        while ((rc = sqlite3_step(s)) == SQLITE_ROW)
          tables.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)));
      sqlite3_finalize(s);
      if (rc != SQLITE_DONE) fail(c, rc, "listing the tables of the old schema");
    }
    for (const auto& t : tables) {
      std::string name;  // quoted as an SQL identifier
      for (char ch : t) name += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      exec(c, "DROP TABLE \"" + name + "\"", "dropping table " + quoted(t) + " of the old schema");
    }
    return "descriptor cache " + quoted(path_) + " was made by an older sfx (cache schema version " +
           std::to_string(old_version) + ", this build uses version " +
           std::to_string(DescriptorCache::kSchemaVersion) + ", whose keys and checksums differ); its " +
           (entries >= 0 ? std::to_string(entries) + " " : std::string()) +
           "entries are discarded and the cache is rebuilt as results are computed";
  }

  void insert(Connection& c, const std::string& kind, const std::string& key, const std::string& value) {
    StatementScope scope(c.put);
    bind_text(c, c.put, 1, kind);
    bind_text(c, c.put, 2, key);
    // A non-null pointer even for an empty value: a null one would bind SQL NULL.
    int rc = sqlite3_bind_blob64(c.put, 3, value.data(), value.size(), SQLITE_STATIC);
    if (rc == SQLITE_OK) rc = sqlite3_bind_int64(c.put, 4, to_stored(cache_detail::entry_checksum(kind, key, value)));
    if (rc != SQLITE_OK) fail(c, rc, "binding the value of " + describe(kind, key));
    rc = sqlite3_step(c.put);
    if (rc != SQLITE_DONE)
      fail(c, rc, "writing " + describe(kind, key) + " (" + std::to_string(value.size()) + " bytes)");
  }

  void rollback(Connection& c) {
    StatementScope scope(c.rollback);
    sqlite3_step(c.rollback);  // best effort: SQLite may already have rolled back after an I/O error
  }

  void bind_text(Connection& c, sqlite3_stmt* s, int index, const std::string& text) {
    const int rc = sqlite3_bind_text64(s, index, text.data(), text.size(), SQLITE_STATIC, SQLITE_UTF8);
    if (rc != SQLITE_OK) fail(c, rc, "binding " + quoted(text));
  }

  void step_or_fail(Connection& c, sqlite3_stmt* s, const std::string& doing) {
    StatementScope scope(s);
    const int rc = sqlite3_step(s);
    if (rc != SQLITE_DONE && rc != SQLITE_ROW) fail(c, rc, doing);
  }

  void exec(Connection& c, const std::string& sql, const std::string& doing) {
    const int rc = retry_while_busy([&] { return sqlite3_exec(c.db, sql.c_str(), nullptr, nullptr, nullptr); });
    if (rc != SQLITE_OK) fail(c, rc, doing);
  }

  // Runs a one-row query; `read` gets the row. Returns SQLITE_ROW or the error code.
  template <class Read>
  int query_row(Connection& c, const char* sql, Read read) {
    return retry_while_busy([&] {
      sqlite3_stmt* s = nullptr;
      int rc = sqlite3_prepare_v2(c.db, sql, -1, &s, nullptr);
      if (rc == SQLITE_OK) {
        rc = sqlite3_step(s);
        if (rc == SQLITE_ROW) read(s);
      }
      sqlite3_finalize(s);
      return rc;
    });
  }

  void query_ints(Connection& c, const char* sql, std::initializer_list<std::int64_t*> out) {
    const int rc = query_row(c, sql, [&](sqlite3_stmt* s) {
      int column = 0;
      for (std::int64_t* v : out) *v = sqlite3_column_int64(s, column++);
    });
    if (rc != SQLITE_ROW) fail(c, rc, "reading the database header");
  }

  std::string query_text(Connection& c, const char* sql) {
    std::string value;
    const int rc = query_row(c, sql, [&](sqlite3_stmt* s) {
      const unsigned char* t = sqlite3_column_text(s, 0);
      value = t ? reinterpret_cast<const char*>(t) : "";
    });
    if (rc != SQLITE_ROW) fail(c, rc, std::string("running ") + sql);
    return value;
  }

  void prepare(Connection& c, sqlite3_stmt** s, const char* sql) {
    const int rc = sqlite3_prepare_v3(c.db, sql, -1, SQLITE_PREPARE_PERSISTENT, s, nullptr);
    if (rc != SQLITE_OK)
      throw DataError("descriptor cache " + quoted(path_) + " is marked as an sfx cache of schema version " +
                      std::to_string(DescriptorCache::kSchemaVersion) + " but its tables are damaged (" +
                      sqlite3_errmsg(c.db) + "); delete the file to rebuild it");
  }

  [[noreturn]] void fail(Connection& c, int rc, const std::string& doing) {
    std::string m = "descriptor cache " + quoted(path_) + ": " + doing + " failed: " + sqlite3_errmsg(c.db);
    switch (rc & 0xff) {
      case SQLITE_NOTADB:
        m = "descriptor cache " + quoted(path_) +
            " is not an sfx descriptor cache (not an SQLite database: " + sqlite3_errmsg(c.db) +
            "); it was left untouched: use another cache path (with sfx run: another --out, or --no-cache)";
        break;
      case SQLITE_BUSY:
      case SQLITE_LOCKED:
        m += " (another connection kept the database locked; waited up to " + std::to_string(kBusyTimeoutMs / 1000) +
             " s)";
        break;
      case SQLITE_CORRUPT:
        m += " (the file is damaged; delete it to rebuild the cache)";
        break;
      case SQLITE_FULL:
        m += " (the disk is full)";
        break;
      case SQLITE_READONLY:
      case SQLITE_CANTOPEN:
      case SQLITE_PERM:
        m += " (check that the file and its directory are writable)";
        break;
      default:
        break;
    }
    throw DataError(m);
  }

  std::string describe(const std::string& kind, const std::string& key) const {
    return "entry (kind " + quoted(kind) + ", key " + quoted(key) + ")";
  }

  // A replaced entry is reported again should it break again.
  void forget_reported(const std::string& kind, const std::string& key) {
    std::lock_guard<std::mutex> lock(reported_mutex_);
    if (!reported_.empty()) reported_.erase({kind, key});
  }

  void report_corrupt(const std::string& kind, const std::string& key, const std::string& why) {
    std::lock_guard<std::mutex> lock(reported_mutex_);
    if (!reported_.insert({kind, key}).second) return;
    warnings_("descriptor cache " + quoted(path_) + ": " + describe(kind, key) + " " + why +
              "; treating it as missing (it will be recomputed and replaced)");
  }

  CacheWarningSink warnings_;
  std::mutex pool_mutex_;
  std::vector<std::unique_ptr<Connection>> idle_;
  std::mutex write_mutex_;
  std::mutex reported_mutex_;
  std::set<std::pair<std::string, std::string>> reported_;
};

DescriptorCache::DescriptorCache(const std::string& path, CacheWarningSink warnings)
    : impl_(std::make_unique<Impl>(path, std::move(warnings))) {}

DescriptorCache::~DescriptorCache() = default;

std::optional<std::string> DescriptorCache::get(const std::string& kind, const std::string& key) const {
  return impl_->get(kind, key);
}

void DescriptorCache::put(const std::string& kind, const std::string& key, const std::string& value) {
  impl_->put(kind, key, value);
}

void DescriptorCache::put_many(const std::string& kind,
                               const std::vector<std::pair<std::string, std::string>>& entries) {
  if (entries.empty()) return;
  impl_->put_many(kind, entries);
}

std::size_t DescriptorCache::count(const std::string& kind) const { return impl_->count(kind); }

const std::string& DescriptorCache::path() const { return impl_->path_; }

}  // namespace sfx
