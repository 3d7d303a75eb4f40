// Crash safety and multi-process use: child processes write to a cache and are killed with SIGKILL
// at arbitrary points; every entry a child reported as committed (through a pipe, after put or
// put_many returned) must be present and correct afterwards, and nothing half-written may appear.
#include <catch2/catch.hpp>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <sfx/cache/cache.hpp>
#include <sfx/error.hpp>

#include "cache_test_util.hpp"

using sfx::DescriptorCache;
using sfx_cache_test::sql_text;
using sfx_cache_test::TempDir;
using sfx_cache_test::test_value;

namespace {

// The child's operations, numbered: op % 3 == 0 puts one new entry of kind "single";
// op % 3 == 1 puts 20 new entries plus "latest" (the op number) of kind "batch" in one put_many;
// op % 3 == 2 replaces the entry "overwrite" of kind "single".
constexpr int kBatch = 20;

enum class OpType { single, batch, overwrite };
OpType type_of(std::uint64_t op) { return static_cast<OpType>(op % 3); }

std::string single_key(std::uint64_t op) { return "s" + std::to_string(op); }
std::string batch_key(std::uint64_t op, int j) { return "b" + std::to_string(op) + "." + std::to_string(j); }
std::string value_of(std::uint64_t op, int j = 0) {
  const std::uint64_t seed = op * 64 + static_cast<std::uint64_t>(j);
  return test_value(seed, static_cast<std::size_t>((seed * 7919) % 12001));  // up to 3 pages
}
std::string marker_of(std::uint64_t op) { return "op " + std::to_string(op) + " " + value_of(op, 99); }

void run_op(DescriptorCache& cache, std::uint64_t op) {
  switch (type_of(op)) {
    case OpType::single:
      cache.put("single", single_key(op), value_of(op));
      break;
    case OpType::batch: {
      std::vector<std::pair<std::string, std::string>> entries;
      for (int j = 0; j < kBatch; ++j) entries.emplace_back(batch_key(op, j), value_of(op, j));
      entries.emplace_back("latest", marker_of(op));
      cache.put_many("batch", entries);
      break;
    }
    case OpType::overwrite:
      cache.put("single", "overwrite", marker_of(op));
      break;
  }
}

// Child: open the cache, run ops from `first` on, report each op after it returned. Never returns.
[[noreturn]] void child_writer(const std::string& path, std::uint64_t first, int report_fd) {
  try {
    DescriptorCache cache(path, [](const std::string&) {});
    for (std::uint64_t op = first; op < first + 1000000; ++op) {
      run_op(cache, op);
      if (::write(report_fd, &op, sizeof op) != sizeof op) ::_exit(4);  // parent gone
    }
  } catch (const std::exception& e) {
    std::cerr << "crash-test child: " << e.what() << std::endl;
    ::_exit(3);
  }
  ::_exit(5);
}

// Reads whole 8-byte reports from `fd` into `out`; returns false at end of file.
bool read_reports(int fd, std::vector<std::uint64_t>& out, std::string& partial) {
  char buf[4096];
  const ssize_t n = ::read(fd, buf, sizeof buf);
  if (n < 0 && errno == EINTR) return true;
  if (n <= 0) return false;
  partial.append(buf, static_cast<std::size_t>(n));
  std::size_t i = 0;
  for (; i + 8 <= partial.size(); i += 8) {
    std::uint64_t op;
    std::memcpy(&op, partial.data() + i, 8);
    out.push_back(op);
  }
  partial.erase(0, i);
  return true;
}

struct KilledChild {
  std::vector<std::uint64_t> reports;  // ops the child reported as committed, in order
};

// Forks a writer, waits for `kill_after` reports plus `delay_us`, kills it with SIGKILL and returns
// everything it reported.
KilledChild run_and_kill(const std::string& path, std::uint64_t first, std::size_t kill_after, unsigned delay_us) {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(fds[0]);
    child_writer(path, first, fds[1]);
  }
  ::close(fds[1]);
  KilledChild result;
  std::string partial;
  while (result.reports.size() < kill_after) {
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, 60000);
    if (ready <= 0) break;  // no progress for a minute: the status check below fails
    if (!read_reports(fds[0], result.reports, partial)) break;
  }
  if (delay_us) ::usleep(delay_us);
  ::kill(pid, SIGKILL);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  while (read_reports(fds[0], result.reports, partial)) {
  }
  ::close(fds[0]);
  INFO("child status " << status << " (exit code " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1) << ")");
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(WTERMSIG(status) == SIGKILL);
  REQUIRE(partial.empty());
  return result;
}

}  // namespace

TEST_CASE("SIGKILL at any point keeps every committed entry and no partial batch", "[cache][crash]") {
  TempDir dir;
  const std::string path = dir.file("crash.sqlite");
  std::mt19937 rng(7);
  const std::vector<std::size_t> kill_after = {0, 1, 2, 3, 5, 8, 13, 40, 100, 250};

  std::vector<std::uint64_t> committed_singles, committed_batches;
  std::optional<std::string> latest, overwrite;  // the newest committed values of the replaced entries
  for (std::size_t round = 0; round < kill_after.size(); ++round) {
    const std::uint64_t first = round * 1000000;
    const unsigned delay = std::uniform_int_distribution<unsigned>(0, 3000)(rng);
    INFO("round " << round << ": kill after " << kill_after[round] << " reports + " << delay << " us");
    const KilledChild child = run_and_kill(path, first, kill_after[round], delay);
    for (std::size_t i = 0; i < child.reports.size(); ++i) REQUIRE(child.reports[i] == first + i);
    const std::uint64_t in_flight = first + child.reports.size();  // may or may not have committed
    INFO("child reported " << child.reports.size() << " committed ops");

    REQUIRE(sql_text(path, "PRAGMA integrity_check") == "ok");
    std::vector<std::string> warnings;
    DescriptorCache cache(path, [&](const std::string& m) { warnings.push_back(m); });

    for (std::uint64_t op : child.reports) {
      if (type_of(op) == OpType::single) committed_singles.push_back(op);
      if (type_of(op) == OpType::batch) committed_batches.push_back(op);
    }
    // The op in flight when the child died: all of it or nothing.
    bool landed = false;
    switch (type_of(in_flight)) {
      case OpType::single: {
        const auto got = cache.get("single", single_key(in_flight));
        if (got) {
          CHECK(*got == value_of(in_flight));
          landed = true;
          committed_singles.push_back(in_flight);
        }
        break;
      }
      case OpType::batch: {
        int present = 0;
        for (int j = 0; j < kBatch; ++j) {
          const auto got = cache.get("batch", batch_key(in_flight, j));
          if (got) {
            CHECK(*got == value_of(in_flight, j));
            ++present;
          }
        }
        CHECK((present == 0 || present == kBatch));
        landed = present == kBatch;
        if (landed) committed_batches.push_back(in_flight);
        break;
      }
      case OpType::overwrite:
        landed = cache.get("single", "overwrite") == marker_of(in_flight);
        break;
    }
    // Replaced entries hold the newest committed value (or the in-flight one if it landed).
    std::optional<std::string> want_latest = latest, want_overwrite = overwrite;
    for (std::uint64_t op : child.reports) {
      if (type_of(op) == OpType::batch) want_latest = marker_of(op);
      if (type_of(op) == OpType::overwrite) want_overwrite = marker_of(op);
    }
    if (landed && type_of(in_flight) == OpType::batch) want_latest = marker_of(in_flight);
    if (landed && type_of(in_flight) == OpType::overwrite) want_overwrite = marker_of(in_flight);
    CHECK(cache.get("batch", "latest") == want_latest);
    CHECK(cache.get("single", "overwrite") == want_overwrite);
    latest = want_latest;
    overwrite = want_overwrite;

    // Every entry committed in this and all earlier rounds, and not one row more.
    for (std::uint64_t op : committed_singles) REQUIRE(cache.get("single", single_key(op)) == value_of(op));
    for (std::uint64_t op : committed_batches)
      for (int j = 0; j < kBatch; ++j) REQUIRE(cache.get("batch", batch_key(op, j)) == value_of(op, j));
    CHECK(cache.count("single") == committed_singles.size() + (overwrite ? 1 : 0));
    CHECK(cache.count("batch") == committed_batches.size() * kBatch + (latest ? 1 : 0));
    CHECK(warnings.empty());
  }
  // The rounds did exercise the interesting states.
  CHECK(committed_batches.size() >= 50);
}

TEST_CASE("SIGKILL while the cache file is being created leaves a usable file", "[cache][crash]") {
  std::mt19937 rng(11);
  for (int round = 0; round < 15; ++round) {
    TempDir dir;
    const std::string path = dir.file("young.sqlite");
    const unsigned delay = std::uniform_int_distribution<unsigned>(0, 4000)(rng);
    INFO("round " << round << ": kill after " << delay << " us");
    const KilledChild child = run_and_kill(path, 0, 0, delay);
    DescriptorCache cache(path);
    for (std::uint64_t op : child.reports)
      if (type_of(op) == OpType::single) REQUIRE(cache.get("single", single_key(op)) == value_of(op));
    cache.put("after", "crash", "ok");
    CHECK(cache.get("after", "crash") == std::string("ok"));
  }
}

TEST_CASE("processes writing one cache concurrently lose nothing", "[cache][crash]") {
  TempDir dir;
  const std::string path = dir.file("shared.sqlite");
  const int children = 3, ops = 90;
  std::vector<pid_t> pids;
  for (int c = 0; c < children; ++c) {
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      int code = 0;
      try {
        DescriptorCache cache(path);  // all open a file that does not exist yet
        for (int i = 0; i < ops; ++i) run_op(cache, static_cast<std::uint64_t>(c) * 1000000 + i);
      } catch (const std::exception& e) {
        std::cerr << "writer " << c << ": " << e.what() << std::endl;
        code = 3;
      }
      ::_exit(code);
    }
    pids.push_back(pid);
  }
  for (pid_t pid : pids) {
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
  }
  DescriptorCache cache(path);
  std::size_t singles = 0, batches = 0;
  std::vector<std::string> last_markers;  // each writer's final "latest"
  for (int c = 0; c < children; ++c) {
    for (int i = 0; i < ops; ++i) {
      const std::uint64_t op = static_cast<std::uint64_t>(c) * 1000000 + i;
      if (type_of(op) == OpType::single) {
        REQUIRE(cache.get("single", single_key(op)) == value_of(op));
        ++singles;
      } else if (type_of(op) == OpType::batch) {
        for (int j = 0; j < kBatch; ++j) REQUIRE(cache.get("batch", batch_key(op, j)) == value_of(op, j));
        ++batches;
        if (last_markers.size() == static_cast<std::size_t>(c)) last_markers.emplace_back();
        last_markers[c] = marker_of(op);
      }
    }
  }
  CHECK(cache.count("single") == singles + 1);
  CHECK(cache.count("batch") == batches * kBatch + 1);
  // The shared entries hold the final value of one of the writers.
  const auto latest = cache.get("batch", "latest");
  REQUIRE(latest.has_value());
  CHECK(std::find(last_markers.begin(), last_markers.end(), *latest) != last_markers.end());
}
