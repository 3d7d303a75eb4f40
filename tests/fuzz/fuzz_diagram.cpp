// libFuzzer target: the diagram text parser (GUDHI/Hera format), plus two round trips that must
// be exact: parse -> to_diagram_text -> parse, and encode -> decode of the binary cache form.
// Inputs starting with the binary magic "SFXD" go through the strict decoder instead, twice: as
// they are (the checksum almost always rejects them) and with the trailing CRC-32 recomputed, so
// that the fuzzer reaches the checks behind it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>

#include <zlib.h>

#include <sfx/diagram_io.hpp>
#include <sfx/error.hpp>

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_diagram: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  if (input.compare(0, 4, "SFXD") == 0) {
    std::string fixed = input;
    if (fixed.size() >= 8) {
      const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(fixed.data()), static_cast<uInt>(fixed.size() - 4));
      for (int i = 0; i < 4; ++i) fixed[fixed.size() - 4 + i] = static_cast<char>((crc >> (8 * i)) & 0xFF);
    }
    for (const std::string* bytes : {&input, static_cast<const std::string*>(&fixed)}) {
      try {
        const sfx::SizeFunction sf = sfx::decode_size_function(*bytes);
        if (sfx::encode_size_function(sf) != *bytes) fail("a decoded descriptor re-encodes differently", "");
      } catch (const sfx::Error&) {
      }
    }
    return 0;
  }
  sfx::SizeFunction sf;
  try {
    sf = sfx::parse_diagram_text(input, "fuzz");
  } catch (const sfx::Error&) {
    return 0;
  }
  std::size_t entries = 0;
  for (const auto& p : sf.cornerpoints) entries += p.multiplicity;
  for (const auto& l : sf.cornerlines) entries += l.multiplicity;
  if (entries > size) fail("more entries than the input has bytes", std::to_string(entries));
  const std::string text = sfx::to_diagram_text(sf);
  sfx::SizeFunction again;
  try {
    again = sfx::parse_diagram_text(text, "fuzz (written back)");
  } catch (const sfx::Error& e) {
    fail("the written text does not parse", std::string(e.what()) + "\n" + text);
  }
  if (!(again == sf)) fail("parse -> write -> parse changed the size function", text);
  try {
    if (!(sfx::decode_size_function(sfx::encode_size_function(sf)) == sf)) fail("binary round trip differs", text);
  } catch (const sfx::Error& e) {
    fail("binary round trip threw", e.what());
  }
  return 0;
}
