// cache_key(): a stable, unambiguous 128-bit digest (XXH3-128 of the length-prefixed parts).
#include <catch2/catch.hpp>

#include <bitset>
#include <random>
#include <string>
#include <unordered_set>
#include <vector>

#include <sfx/cache/cache.hpp>

namespace {

std::uint64_t half(const std::string& key, int which) { return std::stoull(key.substr(16 * which, 16), nullptr, 16); }

int bits_differ(std::uint64_t a, std::uint64_t b) { return static_cast<int>(std::bitset<64>(a ^ b).count()); }

}  // namespace

TEST_CASE("cache_key matches an independent reimplementation", "[cache][cache_key]") {
  // From tests/unit/cache/cache_key_reference.py (the encoding written from the specification and
  // hashed by xxh128sum, not by the C++). The digest names entries on disk: if this fails, existing
  // caches silently stop hitting unless DescriptorCache::kSchemaVersion changes with it.
  CHECK(sfx::cache_key({}) == "99aa06d3014798d86001c324468d497f");  // XXH3-128 of no bytes
  CHECK(sfx::cache_key({""}) == "2c0a8a99dc147d5445c3b49d035665b2");
  CHECK(sfx::cache_key({"abc"}) == "45bcdc88efffd44520b986a5e7fe1438");
  CHECK(sfx::cache_key({"ab", "c"}) == "f2eda2708bcfd51cc05c0ee4c9f60440");
  CHECK(sfx::cache_key({"mesh-17.off", "f3-geodesic", "samples=64"}) == "106482f8613e6c538b3ec3112b18c83b");
  CHECK(sfx::cache_key({std::string(1000, 'x')}) == "9ded8b00f48e420af32d4d8b7c06495d");
}

TEST_CASE("cache_key is 32 lowercase hex digits and the same for both overloads", "[cache][cache_key]") {
  const std::string k = sfx::cache_key({"mesh", "params"});
  REQUIRE(k.size() == 32);
  for (char c : k) CHECK(((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')));
  CHECK(sfx::cache_key(std::vector<std::string>{"mesh", "params"}) == k);
  CHECK(sfx::cache_key({"mesh", "params"}) == k);
}

TEST_CASE("cache_key joins its parts unambiguously", "[cache][cache_key]") {
  const std::vector<std::vector<std::string>> inputs = {{},
                                                        {""},
                                                        {"", ""},
                                                        {"abc"},
                                                        {"ab", "c"},
                                                        {"a", "bc"},
                                                        {"abc", ""},
                                                        {"", "abc"},
                                                        {"a", "b", "c"},
                                                        {"b", "a"},
                                                        {"a", "b"},
                                                        {std::string("a\0b", 3)},
                                                        {"a", std::string("b\0", 2)},
                                                        {std::string(8, '\0')},
                                                        {std::string(1, '\x03'), "abc"},  // looks like a length prefix
                                                        {"\x03", "", "", "", "", "", "", "abc"}};
  std::unordered_set<std::string> seen;
  for (const auto& parts : inputs) {
    INFO("input #" << seen.size());
    CHECK(seen.insert(sfx::cache_key(parts)).second);
  }
}

TEST_CASE("cache_key: no collisions among 200000 similar inputs, in either half", "[cache][cache_key]") {
  std::unordered_set<std::string> full;
  std::unordered_set<std::uint64_t> first, second;
  for (int mesh = 0; mesh < 400; ++mesh) {
    for (int p = 0; p < 500; ++p) {
      const std::string k = sfx::cache_key({std::to_string(mesh) + ".off", "samples=" + std::to_string(p)});
      full.insert(k);
      first.insert(half(k, 0));
      second.insert(half(k, 1));
    }
  }
  CHECK(full.size() == 200000);
  CHECK(first.size() == 200000);
  CHECK(second.size() == 200000);
}

TEST_CASE("cache_key: flipping any input bit flips about half the bits of each half", "[cache][cache_key]") {
  std::mt19937_64 rng(20240601);
  const int trials = 100;
  for (std::size_t size : {1u, 7u, 8u, 9u, 24u, 61u}) {
    std::vector<double> per_bit_sum(size * 8, 0.0);
    double total[2] = {0, 0};
    for (int t = 0; t < trials; ++t) {
      std::string s(size, '\0');
      for (auto& c : s) c = static_cast<char>(rng());
      const std::string base = sfx::cache_key({"prefix", s});
      for (std::size_t bit = 0; bit < size * 8; ++bit) {
        std::string f = s;
        f[bit / 8] = static_cast<char>(f[bit / 8] ^ (1 << (bit % 8)));
        const std::string k = sfx::cache_key({"prefix", f});
        for (int h = 0; h < 2; ++h) {
          const int d = bits_differ(half(base, h), half(k, h));
          total[h] += d;
          per_bit_sum[bit] += d;
        }
      }
    }
    INFO("input size " << size);
    for (int h = 0; h < 2; ++h) {
      const double mean = total[h] / (trials * size * 8.0);
      INFO("hash " << h);
      CHECK(mean > 31.0);
      CHECK(mean < 33.0);
    }
    // No input bit is weak: each one moves ~32 bits of each half on average (binomial sd ~0.6).
    for (std::size_t bit = 0; bit < size * 8; ++bit) {
      INFO("input bit " << bit);
      CHECK(per_bit_sum[bit] / (2.0 * trials) > 29.0);
      CHECK(per_bit_sum[bit] / (2.0 * trials) < 35.0);
    }
  }
}
