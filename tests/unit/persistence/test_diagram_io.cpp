// Diagram text files (round trip, GUDHI/Hera interchange, errors with line numbers) and the
// binary descriptor (round trip, size, rejection of every truncation and every bit flip).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

#include <zlib.h>

#include <sys/stat.h>
#include <sys/types.h>

#include <filesystem>
#include <thread>

#include <gudhi/reader_utils.h>
#include <hera/bottleneck/diagram_reader.h>

#include <sfx/error.hpp>
#include <sfx/persistence/diagram_io.hpp>
#include <sfx/persistence/distances.hpp>
#include <sfx/persistence/persistence.hpp>

#include "support/temp_dir.hpp"
#include "unit/persistence/random_graphs.hpp"

using Catch::Matchers::Contains;
using sfx::DescriptorEncoding;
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
    for (std::uint32_t k = 0; k < l.multiplicity; ++k) out.emplace_back(l.x, std::numeric_limits<double>::infinity());
  std::sort(out.begin(), out.end());
  return out;
}

std::string temp_path(const std::string& name) { return std::string(SFX_BINARY_DIR) + "/" + name; }

// Every truncation and every single-bit flip of a valid descriptor is refused.
void require_rejects_damage(const std::string& bytes) {
  for (std::size_t len = 0; len < bytes.size(); ++len)
    REQUIRE_THROWS_AS(sfx::decode_size_function(bytes.substr(0, len)), sfx::DataError);
  for (std::size_t i = 0; i < bytes.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::string corrupt = bytes;
      corrupt[i] = static_cast<char>(corrupt[i] ^ (1 << bit));
      INFO("byte " << i << " bit " << bit);
      REQUIRE_THROWS_AS(sfx::decode_size_function(corrupt), sfx::DataError);
    }
}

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

TEST_CASE("diagram text parser accepts comments and blanks and spacing and infinity spellings",
          "[persistence][diagram_io]") {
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
  // A UTF-8 byte-order mark at the start is not part of the first number.
  CHECK(sfx::parse_diagram_text("\xEF\xBB\xBF"
                                "1 2\n",
                                "bom.txt")
            .cornerpoints == std::vector<sfx::Cornerpoint>{{1, 2, 1}});
}

TEST_CASE("diagram text: a size function too large for text is refused, not expanded", "[persistence][diagram_io]") {
  SizeFunction sf;
  sf.cornerpoints = {{0, 1, 0xFFFFFFFFu}};
  CHECK_THROWS_WITH(sfx::to_diagram_text(sf), Contains("4294967295 lines") && Contains("--info"));
  sf.cornerpoints = {{0, 1, 3}};
  CHECK(sfx::to_diagram_text(sf) == "0 1\n0 1\n0 1\n");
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
  // Numbers a double cannot hold are refused, not read as inf (a cornerline) or 0 (dropped).
  CHECK_THROWS_WITH(sfx::parse_diagram_text("0 1e400\n", "d.txt"),
                    Contains("d.txt:1:") && Contains("'1e400' (death column) is out of the range of a double"));
  CHECK_THROWS_WITH(sfx::parse_diagram_text("1 2\n1e-400 1e-399\n", "d.txt"),
                    Contains("d.txt:2:") && Contains("'1e-400' (birth column) is out of the range"));
  CHECK_THROWS_WITH(sfx::parse_diagram_text("-1e999 0\n", "d.txt"), Contains("out of the range"));
  // The smallest subnormal and the largest double are still numbers.
  const SizeFunction edge = sfx::parse_diagram_text("0 5e-324\n0 1.7976931348623157e308\n", "d.txt");
  CHECK(edge.cornerpoints.size() == 2);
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
  require_rejects_damage(bytes);
  REQUIRE_THROWS_WITH(sfx::decode_size_function(bytes + "x"), Contains("trailing bytes"));
  CHECK_THROWS_WITH(sfx::decode_size_function(std::string("GIF89a") + bytes.substr(6)), Contains("wrong magic"));
  std::string newer = bytes;
  newer[4] = 3;
  CHECK_THROWS_WITH(sfx::decode_size_function(newer), Contains("version 3") && Contains("newer"));
  CHECK_THROWS_WITH(sfx::decode_size_function(bytes.substr(0, 30)), Contains("truncated"));
}

TEST_CASE("binary descriptor decoder validates values even with a valid checksum", "[persistence][diagram_io]") {
  // Hand-build descriptors whose checksum is right but whose content is not canonical.
  auto with_points = [](std::vector<sfx::Cornerpoint> pts) {
    std::string out = "SFXD";
    auto u16 = [&](std::uint16_t v) {
      out.push_back(char(v & 0xFF));
      out.push_back(char(v >> 8));
    };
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
  // -0 is not canonical (it is written as 0), so a valid descriptor always re-encodes to itself.
  CHECK_THROWS_WITH(sfx::decode_size_function(with_points({{-0.0, 1, 1}})), Contains("-0"));
  CHECK_THROWS_WITH(sfx::decode_size_function(with_points({{-1, -0.0, 1}})), Contains("-0"));
}

namespace {

// What compact_single must decode to, computed independently: each value rounded to binary32,
// then the canonical form (diagonal points dropped, coinciding entries merged).
// (Through volatile: GCC 12.2 -O2 can fold double -> float -> double away, see diagram_io.cpp.)
double nearest_float(double v) {
  volatile float f = static_cast<float>(v);
  return f;
}

SizeFunction rounded_to_float(const SizeFunction& sf) {
  SizeFunction r;
  for (const auto& p : sf.cornerpoints) {
    const double x = nearest_float(p.x), y = nearest_float(p.y);
    if (x < y) r.cornerpoints.push_back({x, y, p.multiplicity});
  }
  for (const auto& l : sf.cornerlines) r.cornerlines.push_back({nearest_float(l.x), l.multiplicity});
  sfx::canonicalize(r);
  return r;
}

// Values spread over many magnitudes with full 53-bit mantissas, as real measuring functions give.
SizeFunction random_real_function(std::mt19937_64& rng, std::size_t nodes) {
  auto g = sfx::testing::random_size_graph(rng, nodes);
  std::uniform_real_distribution<double> scale(-30, 30), jitter(0, 1);
  const double s = std::ldexp(1.0, static_cast<int>(scale(rng)));
  for (double& v : g.phi) v = (v + jitter(rng) * 1e-3) * s;
  return sfx::size_function(g.n, g.edges, g.phi);
}

}  // namespace

TEST_CASE("compact descriptors: compact_exact is lossless and re-encodes to the same bytes",
          "[persistence][diagram_io]") {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 500; ++trial) {
    const SizeFunction sf = random_real_function(rng, 1 + trial % 120);
    const std::string bytes = sfx::encode_size_function(sf, DescriptorEncoding::compact_exact);
    bool small_counts = sf.cornerpoints.size() < 128 && sf.cornerlines.size() < 128;
    for (const auto& p : sf.cornerpoints) small_counts = small_counts && p.multiplicity < 128;
    for (const auto& l : sf.cornerlines) small_counts = small_counts && l.multiplicity < 128;
    if (small_counts) CHECK(bytes.size() == 14 + 17 * sf.cornerpoints.size() + 9 * sf.cornerlines.size());
    DescriptorEncoding found = DescriptorEncoding::exact;
    REQUIRE(sfx::decode_size_function(bytes, &found) == sf);
    CHECK(found == DescriptorEncoding::compact_exact);
    CHECK(sfx::encode_size_function(sf, found) == bytes);
  }
  DescriptorEncoding found = DescriptorEncoding::compact_single;
  sfx::decode_size_function(sfx::encode_size_function(SizeFunction{}), &found);
  CHECK(found == DescriptorEncoding::exact);
}

TEST_CASE("compact descriptors: compact_single moves no point farther than its error bound",
          "[persistence][diagram_io]") {
  std::mt19937_64 rng(12);
  int lossy = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const SizeFunction sf = random_real_function(rng, 1 + trial % 200);
    const std::string bytes = sfx::encode_size_function(sf, DescriptorEncoding::compact_single);
    DescriptorEncoding found = DescriptorEncoding::exact;
    const SizeFunction back = sfx::decode_size_function(bytes, &found);
    REQUIRE(found == DescriptorEncoding::compact_single);
    REQUIRE(back == rounded_to_float(sf));
    CHECK(sfx::encode_size_function(back, DescriptorEncoding::compact_single) == bytes);  // idempotent
    if (!(back == sf)) ++lossy;

    const double bound = sfx::compact_single_error_bound(sf);
    double largest = 0;
    for (const auto& p : sf.cornerpoints) largest = std::max({largest, std::abs(p.x), std::abs(p.y)});
    for (const auto& l : sf.cornerlines) largest = std::max(largest, std::abs(l.x));
    CHECK(bound == std::ldexp(largest, -24));
    // The distances round the diagonal cost: allow a few ulps of the largest coordinate.
    const double slack = 8 * std::numeric_limits<double>::epsilon() * largest;
    const double d = sfx::matching_distance(sf, back);
    INFO("trial " << trial << ": d = " << d << ", bound = " << bound);
    REQUIRE(d <= bound + slack);
    REQUIRE(sfx::hausdorff_distance(sf, back) <= d + slack);
  }
  CHECK(lossy > 1900);  // the inputs have full mantissas, so the bound is exercised, not vacuous
}

TEST_CASE("compact descriptors: rounding drops points it puts on the diagonal and merges coinciding ones",
          "[persistence][diagram_io]") {
  SizeFunction sf;
  const double one_up = std::nextafter(1.0, 2.0);  // rounds to 1.0f
  sf.cornerpoints = {{0.5, 2.0, 1}, {0.5, std::nextafter(2.0, 3.0), 2}, {1.0, one_up, 1}};
  sf.cornerlines = {{-1.0, 1}, {std::nextafter(-1.0, 0.0), 1}};
  const SizeFunction back =
      sfx::decode_size_function(sfx::encode_size_function(sf, DescriptorEncoding::compact_single));
  REQUIRE(back.cornerpoints.size() == 1);
  CHECK(back.cornerpoints[0] == sfx::Cornerpoint{0.5, 2.0, 3});
  REQUIRE(back.cornerlines.size() == 1);
  CHECK(back.cornerlines[0] == sfx::Cornerline{-1.0, 2});
  const double bound = sfx::compact_single_error_bound(sf);
  CHECK(sfx::matching_distance(sf, back) <= bound);
  CHECK(sfx::matching_distance(sf, back) > 0);
}

TEST_CASE("compact descriptors: the error bound is that of the canonical form the encoder stores",
          "[persistence][diagram_io]") {
  // A diagonal point and a multiplicity-0 entry are dropped before encoding, so their extreme
  // values do not force binary64: the descriptor is rounded and the bound must say so.
  SizeFunction sf;
  sf.cornerpoints = {{1e-40, 1e-40, 1}, {0.1, 0.3, 1}, {0.0, 1e39, 0}};
  sf.cornerlines = {{0.1, 1}};
  DescriptorEncoding found = DescriptorEncoding::exact;
  const SizeFunction back =
      sfx::decode_size_function(sfx::encode_size_function(sf, DescriptorEncoding::compact_single), &found);
  CHECK(found == DescriptorEncoding::compact_single);
  const double bound = sfx::compact_single_error_bound(sf);
  CHECK(bound == std::ldexp(0.3, -24));
  CHECK(sfx::matching_distance(sf, back) > 0);
  CHECK(sfx::matching_distance(sf, back) <= bound);
}

TEST_CASE("compact descriptors: values without a normal binary32 neighbour keep the descriptor in binary64",
          "[persistence][diagram_io]") {
  for (double extreme : {1e-40, -3e-39, 1e39, -1e300, 5e-324}) {
    SizeFunction sf;
    sf.cornerpoints = {{0.25, 1.0 / 3.0, 1}};
    if (extreme < 0)
      sf.cornerlines = {{extreme, 1}};
    else
      sf.cornerpoints.push_back({1.0, 1.0 + extreme, 1});
    if (extreme > 0 && extreme < 1) sf.cornerpoints.back() = {0.0, extreme, 1};
    sfx::canonicalize(sf);
    INFO("extreme " << extreme);
    const std::string bytes = sfx::encode_size_function(sf, DescriptorEncoding::compact_single);
    DescriptorEncoding found = DescriptorEncoding::compact_single;
    CHECK(sfx::decode_size_function(bytes, &found) == sf);  // lossless
    CHECK(found == DescriptorEncoding::compact_exact);
    CHECK(sfx::compact_single_error_bound(sf) == 0.0);
    CHECK(bytes == sfx::encode_size_function(sf, DescriptorEncoding::compact_exact));
  }
}

TEST_CASE("compact descriptors: a real-sized diagram fits in 1 KB", "[persistence][diagram_io]") {
  // The largest size function of the SHREC sweep has 91 cornerpoints and one cornerline.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0, 0.25);
  SizeFunction sf;
  for (int k = 0; k < 91; ++k) {
    const double x = u(rng);
    sf.cornerpoints.push_back({x, x + u(rng) + 1e-5, 1});
  }
  sf.cornerlines = {{0.0123456789, 1}};
  sfx::canonicalize(sf);
  REQUIRE(sf.cornerpoints.size() == 91);
  CHECK(sfx::encode_size_function(sf).size() == 1852);  // version 1: over 1 KB
  CHECK(sfx::encode_size_function(sf, DescriptorEncoding::compact_exact).size() == 14 + 17 * 91 + 9);
  CHECK(sfx::encode_size_function(sf, DescriptorEncoding::compact_single).size() == 14 + 9 * 91 + 5);
  CHECK(sfx::encode_size_function(sf, DescriptorEncoding::compact_single).size() <= 1024);
}

TEST_CASE("compact descriptors: layout of version 2", "[persistence][diagram_io]") {
  SizeFunction sf;
  sf.cornerpoints = {{1, 2, 300}};
  sf.cornerlines = {{-0.5, 1}};
  const std::string bytes = sfx::encode_size_function(sf, DescriptorEncoding::compact_single);
  REQUIRE(bytes.size() == 8 + 1 + 1 + (4 + 4 + 2) + (4 + 1) + 4);
  CHECK(bytes.substr(0, 4) == "SFXD");
  CHECK(bytes[4] == 2);
  CHECK(bytes[5] == 0);
  CHECK(bytes[6] == 1);  // binary32 flag
  CHECK(bytes[8] == 1);  // P
  CHECK(bytes[9] == 1);  // L
  // 1.0f = 0x3F800000, little-endian.
  CHECK(static_cast<unsigned char>(bytes[10]) == 0x00);
  CHECK(static_cast<unsigned char>(bytes[13]) == 0x3F);
  CHECK(static_cast<unsigned char>(bytes[12]) == 0x80);
  // multiplicity 300 = 0b10_0101100: LEB128 0xAC 0x02.
  CHECK(static_cast<unsigned char>(bytes[18]) == 0xAC);
  CHECK(static_cast<unsigned char>(bytes[19]) == 0x02);
  const std::string wide = sfx::encode_size_function(sf, DescriptorEncoding::compact_exact);
  CHECK(wide[6] == 0);
  CHECK(wide.size() == 8 + 2 + (16 + 2) + (8 + 1) + 4);
}

TEST_CASE("compact descriptors: the decoder rejects every truncation, every bit flip and non-canonical varints",
          "[persistence][diagram_io]") {
  SizeFunction sf;
  sf.cornerpoints = {{0.25, 1.5, 1}, {0.5, 0.75, 200}};
  sf.cornerlines = {{-3, 1}};
  for (auto encoding : {DescriptorEncoding::compact_exact, DescriptorEncoding::compact_single}) {
    const std::string bytes = sfx::encode_size_function(sf, encoding);
    require_rejects_damage(bytes);
    REQUIRE_THROWS_AS(sfx::decode_size_function(bytes + "x"), sfx::DataError);
    for (std::size_t i = 8; i < bytes.size(); ++i) {  // past the header, damage reads as damage
      std::string corrupt = bytes;
      corrupt[i] = static_cast<char>(corrupt[i] ^ 0x40);
      REQUIRE_THROWS_WITH(sfx::decode_size_function(corrupt), Contains("checksum mismatch"));
    }
    std::string flags = bytes;
    flags[6] = 4;
    CHECK_THROWS_WITH(sfx::decode_size_function(flags), Contains("unknown flags 4"));
  }

  // Hand-built version-2 descriptors with a correct checksum.
  auto build = [](const std::string& body, std::uint16_t flags) {
    std::string out = "SFXD";
    out.push_back(2);
    out.push_back(0);
    out.push_back(static_cast<char>(flags));
    out.push_back(0);
    out += body;
    const uLong crc = ::crc32(0L, reinterpret_cast<const Bytef*>(out.data()), static_cast<uInt>(out.size()));
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((crc >> (8 * i)) & 0xFF));
    return out;
  };
  auto f32 = [](float f) {
    std::uint32_t v;
    std::memcpy(&v, &f, 4);
    std::string s;
    for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
    return s;
  };
  const std::string point = f32(1.0f) + f32(2.0f);
  CHECK(sfx::decode_size_function(build(std::string("\x01\x00", 2) + point + "\x01", 1)).cornerpoints.size() == 1);
  CHECK_THROWS_WITH(sfx::decode_size_function(build(std::string("\x81\x00\x00", 3) + point + "\x01", 1)),
                    Contains("shortest encoding"));
  CHECK_THROWS_WITH(
      sfx::decode_size_function(build(std::string("\x01\x00", 2) + point + std::string("\x81\x00", 2), 1)),
      Contains("shortest encoding"));
  CHECK_THROWS_WITH(sfx::decode_size_function(build(std::string("\x01\x00", 2) + point + "\xFF\xFF\xFF\xFF\x1F", 1)),
                    Contains("32 bits"));
  CHECK_THROWS_WITH(sfx::decode_size_function(build(std::string("\x01\x00", 2) + point + std::string("\x00", 1), 1)),
                    Contains("multiplicity 0"));
  CHECK_THROWS_WITH(sfx::decode_size_function(build(std::string("\x01\x00", 2) + f32(2.0f) + f32(1.0f) + "\x01", 1)),
                    Contains("x < y"));
  CHECK_THROWS_WITH(sfx::decode_size_function(build(std::string("\x01\x00", 2) + f32(1e-40f) + f32(2.0f) + "\x01", 1)),
                    Contains("subnormal"));
  CHECK_THROWS_WITH(sfx::decode_size_function(build(std::string("\xFF\xFF\xFF\x0F\x00", 5) + point + "\x01", 1)),
                    Contains("truncated") && Contains("33554431 cornerpoints"));
}

TEST_CASE("descriptors: -0.0 and +0.0 give the same bytes in every encoding", "[persistence][diagram_io]") {
  // They compare equal, so a size function must not depend on which one φ or the input carried.
  const double negative_zero = -0.0;
  REQUIRE(std::signbit(negative_zero));
  SizeFunction a, b;
  a.cornerpoints = {{negative_zero, 1.0, 1}, {0.0, 1.0, 1}, {-1.0, negative_zero, 2}};
  a.cornerlines = {{negative_zero, 1}};
  b.cornerpoints = {{0.0, 1.0, 1}, {negative_zero, 1.0, 1}, {-1.0, 0.0, 2}};
  b.cornerlines = {{0.0, 1}};
  sfx::canonicalize(a);
  sfx::canonicalize(b);
  REQUIRE(a.cornerpoints.size() == 2);
  CHECK(a.cornerpoints[1].multiplicity == 2);
  for (const SizeFunction* sf : {&a, &b}) {
    for (const auto& p : sf->cornerpoints) {
      CHECK_FALSE((p.x == 0 && std::signbit(p.x)));
      CHECK_FALSE((p.y == 0 && std::signbit(p.y)));
    }
    CHECK_FALSE(std::signbit(sf->cornerlines[0].x));
  }
  for (DescriptorEncoding enc :
       {DescriptorEncoding::exact, DescriptorEncoding::compact_exact, DescriptorEncoding::compact_single})
    CHECK(sfx::encode_size_function(a, enc) == sfx::encode_size_function(b, enc));
  CHECK(sfx::to_diagram_text(a) == sfx::to_diagram_text(b));

  // The same from the graph: a path 0 - 1 - 2 with φ = (±0, 1, ±0) in either sign.
  const std::vector<std::array<std::uint32_t, 2>> path{{0, 1}, {1, 2}};
  const SizeFunction from_negative = sfx::size_function(3, path, {negative_zero, 1.0, negative_zero});
  const SizeFunction from_positive = sfx::size_function(3, path, {0.0, 1.0, 0.0});
  CHECK(sfx::encode_size_function(from_negative) == sfx::encode_size_function(from_positive));
}

TEST_CASE("descriptor files: a symbolic link stays a link, a FIFO is written into, a folder is refused",
          "[persistence][diagram_io]") {
  namespace fs = std::filesystem;
  const sfx::testing::TempDir dir("diagram-targets");
  SizeFunction sf;
  sf.cornerpoints = {{0, 1, 2}};
  sf.cornerlines = {{0, 1}};
  const std::string expected = sfx::encode_size_function(sf, sfx::DescriptorEncoding::exact);

  // A link (also a dangling one, and a chain): the file it names gets the bytes.
  const std::string target = dir.write("target.sfxd", "old");
  fs::create_symlink("target.sfxd", dir.file("link.sfxd"));
  fs::create_symlink("link.sfxd", dir.file("link2.sfxd"));
  sfx::write_size_function_file(dir.file("link2.sfxd"), sf, sfx::DescriptorEncoding::exact);
  CHECK(fs::is_symlink(dir.file("link.sfxd")));
  CHECK(fs::is_symlink(dir.file("link2.sfxd")));
  CHECK(sfx::testing::read_bytes(target) == expected);
  fs::create_symlink("not-yet.sfxd", dir.file("dangling.sfxd"));
  sfx::write_size_function_file(dir.file("dangling.sfxd"), sf, sfx::DescriptorEncoding::exact);
  CHECK(fs::is_symlink(dir.file("dangling.sfxd")));
  CHECK(sfx::testing::read_bytes(dir.file("not-yet.sfxd")) == expected);

  // A FIFO: a reader gets the bytes, and the FIFO is still there.
  const std::string fifo = dir.file("pipe");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::string received;
  std::thread reader([&] { received = sfx::testing::read_bytes(fifo); });
  sfx::write_size_function_file(fifo, sf, sfx::DescriptorEncoding::exact);
  reader.join();
  CHECK(received == expected);
  CHECK(fs::is_fifo(fifo));

  fs::create_directory(dir.file("folder"));
  CHECK_THROWS_WITH(sfx::write_size_function_file(dir.file("folder"), sf, sfx::DescriptorEncoding::exact),
                    Contains("is a folder"));
}
