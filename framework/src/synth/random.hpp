// A small, portable pseudo-random source for the shape generator. std::uniform_*_distribution
// differ between standard libraries, so every draw is made from raw 64-bit words here: the same
// seed gives the same shapes (and byte-identical files) everywhere.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

namespace sfx::synth {

// SplitMix64 (Steele, Lea, Flood 2014): one 64-bit state, full period, good equidistribution.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1) with 53 random bits.
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  // Uniform in degrees, returned in radians.
  double degrees(double lo, double hi) { return uniform(lo, hi) * 3.14159265358979323846 / 180.0; }
  // Uniform integer in [0, n).
  std::uint64_t below(std::uint64_t n) { return n ? next() % n : 0; }
  bool coin(double p = 0.5) { return unit() < p; }

 private:
  std::uint64_t state_;
};

// Mixes several words into one seed (each step a SplitMix64 finalizer), so that nearby seeds,
// classes and model numbers give unrelated streams.
inline std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b) {
  Random r(a ^ (b * 0xd1b54a32d192ed03ull + 0x8cb92ba72f3d8dd7ull));
  r.next();
  return r.next();
}

inline std::uint64_t hash_name(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

}  // namespace sfx::synth
