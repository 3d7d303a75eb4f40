#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace sfx::detail {

Progress::Progress(std::string stage, std::size_t total, bool enabled, std::function<void(const std::string&)> log)
    : stage_(std::move(stage)),
      total_(total),
      enabled_(enabled && total > 0),
      tty_(::isatty(2) == 1),
      log_(std::move(log)),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() { finish(); }

void Progress::tick(std::size_t n) {
  const std::size_t done = done_ += n;
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_print_ > std::chrono::milliseconds(100) || done == total_) {
      last_print_ = now;
      print(done, false);
    }
  } else if (done >= next_report_ && done < total_) {
    next_report_ = done + std::max<std::size_t>(1, total_ / 4);
    print(done, false);
  }
}

void Progress::finish() {
  if (finished_ || !enabled_) return;
  finished_ = true;
  std::lock_guard<std::mutex> lock(mutex_);
  print(done_, true);
}

void Progress::print(std::size_t done, bool final) {
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = secs > 0 ? done / secs : 0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0;
  char line[256];
  if (tty_) {
    const int width = 24;
    const int filled = total_ ? static_cast<int>(width * done / total_) : width;
    std::string bar(filled, '#');
    bar.resize(width, '.');
    std::snprintf(line, sizeof line, "\r%-12s [%s] %zu/%zu  %.1f/s  %s %.0fs ", stage_.c_str(), bar.c_str(), done,
                  total_, rate, final ? "in" : "eta", final ? secs : eta);
    std::fputs(line, stderr);
    if (final) std::fputs("\n", stderr);
    std::fflush(stderr);
  } else {
    std::snprintf(line, sizeof line, "%s: %zu/%zu (%.1f/s, %.1fs)", stage_.c_str(), done, total_, rate, secs);
    log_(line);
  }
}

}  // namespace sfx::detail
