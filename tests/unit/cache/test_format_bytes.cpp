// The bytes of the binary formats, pinned: the size-function descriptors (.sfxd, also stored in
// the cache) and the skeletal-graph container. The values were written by the encoders before
// their little-endian and CRC-32 code moved to framework/src/core/ (byte_order.hpp, crc32.hpp);
// a change here breaks every stored descriptor and needs a new format version.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

#include <zlib.h>

#include <sfx/cache/graph_codec.hpp>
#include <sfx/graph/skeleton.hpp>
#include <sfx/persistence/diagram_io.hpp>

#include "graph_codec_test_util.hpp"
#include "support/shapes.hpp"

namespace {

std::string hex(const std::string& bytes) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) out += {kHex[c >> 4], kHex[c & 0xf]};
  return out;
}

std::uint32_t zlib_crc(const std::string& bytes) {
  return static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

}  // namespace

TEST_CASE("size-function descriptors keep their bytes in all three forms", "[graph_codec][diagram_io]") {
  using sfx::DescriptorEncoding;
  sfx::SizeFunction sf;
  sf.cornerpoints = {{-0.5, 0.25, 2}, {0.1, 1.0 / 3.0, 1}, {0.1, 7.5, 300}};
  sf.cornerlines = {{-2, 1}, {0.75, 129}};  // multiplicities past one varint byte
  const std::string exact =
      "53465844010000000300000002000000000000000000e0bf000000000000d03f020000009a9999999999b93f55555555"
      "5555d53f010000009a9999999999b93f0000000000001e402c01000000000000000000c001000000000000000000e83f"
      "81000000f7ba8b50";
  const std::string compact_exact =
      "53465844020000000302000000000000e0bf000000000000d03f029a9999999999b93f555555555555d53f019a999999"
      "9999b93f0000000000001e40ac0200000000000000c001000000000000e83f81013cffcb97";
  const std::string compact_single =
      "53465844020001000302000000bf0000803e02cdcccc3dabaaaa3e01cdcccc3d0000f040ac02000000c0010000403f81"
      "01792e656e";
  CHECK(hex(sfx::encode_size_function(sf)) == exact);
  CHECK(hex(sfx::encode_size_function(sf, DescriptorEncoding::compact_exact)) == compact_exact);
  CHECK(hex(sfx::encode_size_function(sf, DescriptorEncoding::compact_single)) == compact_single);
  const std::string bytes = sfx::encode_size_function(sf);
  CHECK(zlib_crc(bytes.substr(0, bytes.size() - 4)) == sfx_codec_test::get_u32(bytes, bytes.size() - 4));
}

TEST_CASE("skeletal-graph encodings keep their payload bytes and zlib CRC-32", "[graph_codec]") {
  struct Pin {
    int subdivisions;
    const char* header;  // magic, version, flags, payload size
    std::uint32_t payload_crc;
  };
  for (const Pin& pin : {Pin{0, "53465847010001006008000000000000", 0xa608fbc1u},
                         Pin{1, "5346584701000100c80f000000000000", 0x76f536a0u},
                         Pin{2, "5346584701000100c824000000000000", 0xbb8f4e83u}}) {
    INFO("icosphere(" << pin.subdivisions << "), 4 levels of a height field");
    const sfx::TriangleMesh mesh = sfx::testing::icosphere(pin.subdivisions);
    sfx::SkeletonSettings settings;
    settings.levels = 4;
    const sfx::SkeletalGraph graph =
        sfx::build_skeletal_graph(mesh, sfx::testing::height_field(mesh, {0.3, 0.2, 1}), settings);
    const std::string bytes = sfx::encode_skeletal_graph(graph);
    CHECK(hex(bytes.substr(0, 16)) == pin.header);
    // The compressed bytes are zlib's to choose; the payload they inflate to is sfx's format.
    CHECK(zlib_crc(sfx_codec_test::payload_of(bytes)) == pin.payload_crc);
    CHECK(zlib_crc(bytes.substr(0, bytes.size() - 4)) == sfx_codec_test::get_u32(bytes, bytes.size() - 4));
  }
}
