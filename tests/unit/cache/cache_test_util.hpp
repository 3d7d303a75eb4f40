// Shared helpers for the descriptor-cache tests: scratch directories and raw SQLite access (to
// inspect and tamper with a cache file from outside the class under test).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "support/temp_dir.hpp"

namespace sfx_cache_test {

using sfx::testing::read_bytes;
using sfx::testing::TempDir;
void write_bytes(const std::string& path, const std::string& bytes);

// Raw SQLite, bypassing sfx::DescriptorCache. Throws std::runtime_error on any SQLite error.
void sql_exec(const std::string& db_path, const std::string& sql);
std::int64_t sql_int(const std::string& db_path, const std::string& sql);
std::string sql_text(const std::string& db_path, const std::string& sql);

// A deterministic pseudo-random binary value of `size` bytes (embedded NULs included) from `seed`.
std::string test_value(std::uint64_t seed, std::size_t size);

}  // namespace sfx_cache_test
