#include "allocation_probe.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_active{false};
std::atomic<std::size_t> g_peak{0};
}  // namespace

// Its own translation unit, so that no caller sees malloc/free through inlining.
void* operator new(std::size_t n) {
  if (g_active.load(std::memory_order_relaxed)) {
    std::size_t peak = g_peak.load();
    while (n > peak && !g_peak.compare_exchange_weak(peak, n)) {
    }
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
// Every other unaligned form too: a replaced delete must only ever free what this malloc gave
// (AddressSanitizer reports a mismatch otherwise, e.g. for Catch's nothrow news).
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return ::operator new(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n) { return ::operator new(n); }
void* operator new[](std::size_t n, const std::nothrow_t& tag) noexcept { return ::operator new(n, tag); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace sfx_codec_test {

void start_allocation_probe() {
  g_peak = 0;
  g_active = true;
}

std::size_t stop_allocation_probe() {
  g_active = false;
  return g_peak.load();
}

}  // namespace sfx_codec_test
