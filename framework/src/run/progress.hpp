// Stage progress: a live bar (done/total, rate, ETA) on a terminal, a few plain lines otherwise.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <string>

namespace sfx::detail {

class Progress {
 public:
  Progress(std::string stage, std::size_t total, bool enabled, std::function<void(const std::string&)> log);
  ~Progress();
  void tick(std::size_t n = 1);
  void finish();

 private:
  void print(std::size_t done, bool final);

  std::string stage_;
  std::size_t total_;
  bool enabled_, tty_, finished_ = false;
  std::function<void(const std::string&)> log_;
  std::atomic<std::size_t> done_{0};
  std::size_t next_report_ = 0;
  std::chrono::steady_clock::time_point start_, last_print_;
  std::mutex mutex_;
};

}  // namespace sfx::detail
