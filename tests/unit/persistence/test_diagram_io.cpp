// Diagram text files (round trip, GUDHI/Hera interchange, errors with line numbers) and the
// binary descriptor (round trip, size, rejection of every truncation and every bit flip).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

#include <hera/bottleneck/diagram_reader.h>
#include <gudhi/reader_utils.h>

#include <sfx/diagram_io.hpp>
#include <sfx/error.hpp>
#include <sfx/persistence.hpp>

#include "unit/persistence/random_graphs.hpp"

using Catch::Matchers::Contains;
using sfx::SizeFunction;

namespace {

SizeFunction random_function(std::mt19937_64& rng, std::size_t nodes) {
  const auto g = sfx::testing::random_size_graph(rng, nodes);
  return sfx::size_function(g.n, g.edges, g.phi);
}

// The expanded (birth, death) multiset of a size function, sorted.
std::vector<std::pair<double, double>> expanded(const SizeFunction& sf) {
  std::vector<std::pair<double, double>> out;
  for (const auto& p : sf.cornerpoints)
    for (std::uint32_t k = 0; k < p.multiplicity; ++k) out.emplace_back(p.x, p.y);
  for (const auto& l : sf.cornerlines)
    for (std::uint32_t k = 0; k < l.multiplicity; ++k)
      out.emplace_back(l.x, std::numeric_limits<double>::infinity());
  std::sort(out.begin(), out.end());
  return out;
}

std::string temp_path(const std::string& name) { return std::string(SFX_BINARY_DIR) + "/" + name; }

}  // namespace

TEST_CASE("diagram text: exact form of a small size function", "[persistence][diagram_io]") {
  SizeFunction sf;
  sf.cornerpoints = {{0.1, 2.5, 2}, {1, 3, 1}};
  sf.cornerlines = {{-0.5, 1}};
  CHECK(sfx::to_diagram_text(sf) == "0.1 2.5\n0.1 2.5\n1 3\n-0.5 inf\n");
}

TEST_CASE("diagram text round trip is exact on random size functions", "[persistence][diagram_io]") {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 500; ++trial) {
    const SizeFunction sf = random_function(rng, 1 + trial % 80);
    const std::string text = sfx::to_diagram_text(sf);
    REQUIRE(sfx::parse_diagram_text(text, "round-trip") == sf);
  }
}

TEST_CASE("diagram text is read identically by Hera and GUDHI", "[persistence][diagram_io]") {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    const SizeFunction sf = random_function(rng, 10 + trial * 5);
    const std::string path = temp_path("sfx_diagram_io_" + std::to_string(trial) + ".txt");
    {
      std::ofstream out(path);
      out << sfx::to_diagram_text(sf);
    }
    std::vector<std::pair<double, double>> hera_points;
    REQUIRE(hera::readDiagramPointSet(path, hera_points));
    std::sort(hera_points.begin(), hera_points.end());
    auto gudhi_points = Gudhi::read_persistence_intervals_in_dimension(path);
    std::sort(gudhi_points.begin(), gudhi_points.end());
    std::remove(path.c_str());
    CHECK(hera_points == expanded(sf));
    CHECK(gudhi_points == expanded(sf));
  }
}

TEST_CASE("diagram text parser accepts comments and blanks and spacing and infinity spellings", "[persistence][diagram_io]") {
  const std::string text =
      "# persistence diagram, dimension 0\n"
      "\n"
      "   1.5\t 2.5   # trailing comment\r\n"
      "0 Infinity\n"
      "2.5e0 +INF\n"
      "1.5 2.5\n"
      "3 3\n"  // on the diagonal: counts for nothing
      "   \n";
  const SizeFunction sf = sfx::parse_diagram_text(text, "demo.txt");
  CHECK(sf.cornerpoints == std::vector<sfx::Cornerpoint>{{1.5, 2.5, 2}});
  CHECK(sf.cornerlines == std::vector<sfx::Cornerline>{{0, 1}, {2.5, 1}});
  CHECK(sfx::parse_diagram_text("", "empty.txt").empty());
}

TEST_CASE("diagram text parser reports file and line of garbage", "[persistence][diagram_io]") {
  CHECK_THROWS_AS(sfx::parse_diagram_text("1 2\nfoo 3\n", "d.txt"), sfx::DataError);
  CHECK_THROWS_WITH(sfx::parse_diagram_text("1 2\nfoo 3\n", "d.txt"), Contains("d.txt:2:") && Contains("'foo'"));
  CHECK_THROWS_WITH(sfx::parse_diagram_text("# c\n1\n", "d.txt"), Contains("d.txt:2:") && Contains("found 1 fields"));
  CHECK_THROWS_WITH(sfx::parse_diagram_text("0 1 2\n", "d.txt"), Contains("dimension column"));
  CHECK_THROWS_WITH(sfx::parse_diagram_text("1 2\n\n3 1\n", "d.txt"), Contains("d.txt:3:") && Contains("below birth"));
  CHECK_THROWS_WITH(sfx::parse_diagram_text("nan 1\n", "d.txt"), Contains("NaN"));
  CHECK_THROWS_WITH(sfx::parse_diagram_text("-inf 1\n", "d.txt"), Contains("births are finite"));
  CHECK_THROWS_WITH(sfx::parse_diagram_text("1 -inf\n", "d.txt"), Contains("below birth"));
  CHECK_THROWS_WITH(sfx::parse_diagram_text("1 2x\n", "d.txt"), Contains("'2x'"));
  CHECK_THROWS_WITH(sfx::parse_diagram_text("1 --2\n", "d.txt"), Contains("'--2'"));
}

TEST_CASE("binary descriptor round trip is exact and small", "[persistence][diagram_io]") {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 500; ++trial) {
    const SizeFunction sf = random_function(rng, 1 + trial % 100);
    const std::string bytes = sfx::encode_size_function(sf);
    CHECK(bytes.size() == 20 + 20 * sf.cornerpoints.size() + 12 * sf.cornerlines.size());
    REQUIRE(sfx::decode_size_function(bytes) == sf);
  }
  // A size graph of 50 nodes typically has ~ 20 cornerpoints: well under 1 KB.
  SizeFunction typical;
  for (int k = 0; k < 40; ++k) typical.cornerpoints.push_back({double(k), double(k) + 0.5, 1});
  typical.cornerlines.push_back({-1, 1});
  CHECK(sfx::encode_size_function(typical).size() <= 1024);
  CHECK(sfx::decode_size_function(sfx::encode_size_function(SizeFunction{})).empty());
}

TEST_CASE("binary descriptor layout is little-endian and versioned", "[persistence][diagram_io]") {
  SizeFunction sf;
  sf.cornerpoints = {{1, 2, 3}};
  const std::string bytes = sfx::encode_size_function(sf);
  REQUIRE(bytes.size() == 40);
  CHECK(bytes.substr(0, 4) == "SFXD");
  CHECK(bytes[4] == 1);  // version 1, little-endian u16
  CHECK(bytes[5] == 0);
  CHECK(bytes[8] == 1);  // one cornerpoint entry
  CHECK(bytes[12] == 0);
  // 1.0 = 0x3FF0000000000000: the most significant byte comes last.
  CHECK(static_cast<unsigned char>(bytes[16 + 7]) == 0x3F);
  CHECK(static_cast<unsigned char>(bytes[16 + 6]) == 0xF0);
  CHECK(bytes[32] == 3);  // multiplicity
}

TEST_CASE("binary descriptor decoder rejects every truncation and every bit flip", "[persistence][diagram_io]") {
  SizeFunction sf;
  sf.cornerpoints = {{0.25, 1.5, 1}, {0.5, 0.75, 2}};
  sf.cornerlines = {{-3, 1}};
  const std::string bytes = sfx::encode_size_function(sf);
  for (std::size_t len = 0; len < bytes.size(); ++len)
    REQUIRE_THROWS_AS(sfx::decode_size_function(bytes.substr(0, len)), sfx::DataError);
  REQUIRE_THROWS_WITH(sfx::decode_size_function(bytes + "x"), Contains("trailing bytes"));
  for (std::size_t i = 0; i < bytes.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::string corrupt = bytes;
      corrupt[i] = static_cast<char>(corrupt[i] ^ (1 << bit));
      INFO("byte " << i << " bit " << bit);
      REQUIRE_THROWS_AS(sfx::decode_size_function(corrupt), sfx::DataError);
    }
  CHECK_THROWS_WITH(sfx::decode_size_function(std::string("GIF89a") + bytes.substr(6)), Contains("wrong magic"));
  std::string newer = bytes;
  newer[4] = 2;
  CHECK_THROWS_WITH(sfx::decode_size_function(newer), Contains("version 2") && Contains("newer"));
  CHECK_THROWS_WITH(sfx::decode_size_function(bytes.substr(0, 30)), Contains("truncated"));
}

TEST_CASE("binary descriptor decoder validates values even with a valid checksum", "[persistence][diagram_io]") {
  // Hand-build descriptors whose checksum is right but whose content is not canonical.
  auto with_points = [](std::vector<sfx::Cornerpoint> pts) {
    std::string out = "SFXD";
    auto u16 = [&](std::uint16_t v) { out.push_back(char(v & 0xFF));
      out.push_back(char(v >> 8)); };
    auto u32 = [&](std::uint32_t v) {
      for (int i = 0; i < 4; ++i) out.push_back(char((v >> (8 * i)) & 0xFF));
    };
    auto f64 = [&](double d) {
      std::uint64_t v;
      std::memcpy(&v, &d, 8);
      for (int i = 0; i < 8; ++i) out.push_back(char((v >> (8 * i)) & 0xFF));
    };
    u16(1);
    u16(0);
    u32(static_cast<std::uint32_t>(pts.size()));
    u32(0);
    for (const auto& p : pts) {
      f64(p.x);
      f64(p.y);
      u32(p.multiplicity);
    }
    // CRC-32 (reflected, polynomial 0xEDB88320), independent of the implementation under test.
    std::uint32_t crc = 0xFFFFFFFFu;
    for (unsigned char c : out) {
      crc ^= c;
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    u32(crc ^ 0xFFFFFFFFu);
    return out;
  };
  CHECK(sfx::decode_size_function(with_points({{0, 1, 1}, {0, 2, 1}})).cornerpoints.size() == 2);
  CHECK_THROWS_WITH(sfx::decode_size_function(with_points({{0, 2, 1}, {0, 1, 1}})), Contains("canonical order"));
  CHECK_THROWS_WITH(sfx::decode_size_function(with_points({{0, 1, 1}, {0, 1, 1}})), Contains("canonical order"));
  CHECK_THROWS_WITH(sfx::decode_size_function(with_points({{1, 1, 1}})), Contains("x < y"));
  CHECK_THROWS_WITH(sfx::decode_size_function(with_points({{0, std::nan(""), 1}})), Contains("x < y"));
  CHECK_THROWS_WITH(sfx::decode_size_function(with_points({{0, 1, 0}})), Contains("multiplicity 0"));
}
