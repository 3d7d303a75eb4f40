#include <sfx/persistence/diagram_io.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <sfx/error.hpp>
#include <sfx/persistence/persistence.hpp>

#include "core/byte_order.hpp"
#include "core/crc32.hpp"

namespace sfx {

namespace {

void append_double(std::string& out, double v) {
  if (std::isinf(v)) {
    out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out.append(buf, res.ptr);
}

std::string show(double v) {
  std::string s;
  append_double(s, v);
  return s;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

bool iequals(const std::string& a, const char* b) {
  if (a.size() != std::strlen(b)) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != b[i]) return false;
  return true;
}

// One number of a diagram line; infinities spelled inf/infinity with an optional sign. Sets
// out_of_range (and returns false) for a number a double cannot hold, e.g. 1e400 or 1e-400: read
// as inf or 0 it would silently turn a cornerpoint into a cornerline or drop it.
bool parse_number(const std::string& token, double& value, bool& out_of_range) {
  out_of_range = false;
  std::string body = token;
  bool negative = false;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) {
    negative = body[0] == '-';
    body.erase(0, 1);
  }
  if (iequals(body, "inf") || iequals(body, "infinity")) {
    value = negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return true;
  }
  if (body.empty() || body[0] == '+' || body[0] == '-') return false;
  if (iequals(body, "nan")) {
    value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  double v = 0;
  auto res = std::from_chars(body.data(), body.data() + body.size(), v);
  if (res.ec == std::errc::result_out_of_range && res.ptr == body.data() + body.size()) {
    out_of_range = true;
    return false;
  }
  if (res.ec != std::errc() || res.ptr != body.data() + body.size()) {
    return false;
  }
  value = negative ? -v : v;
  return true;
}

// Little-endian writer/reader of fixed-width fields.
void put_u16(std::string& out, std::uint16_t v) { detail::append_le(out, v, 2); }
void put_u32(std::string& out, std::uint32_t v) { detail::append_le(out, v, 4); }
void put_f64(std::string& out, double d) { detail::append_le(out, detail::bits_of(d), 8); }
void put_f32(std::string& out, float f) { detail::append_le(out, detail::bits_of(f), 4); }
std::uint64_t get_le(const std::string& in, std::size_t at, int bytes) {
  return detail::load_le(in.data() + at, bytes);
}
double get_f64(const std::string& in, std::size_t at) { return detail::double_from_bits(get_le(in, at, 8)); }
float get_f32(const std::string& in, std::size_t at) {
  return detail::float_from_bits(detail::load_le32(in.data() + at));
}

std::uint32_t crc32_of(const std::string& bytes, std::size_t length) { return detail::crc32_of(bytes.data(), length); }

// Unsigned LEB128, at most 5 bytes for a u32; the decoder accepts only the shortest form, so
// that a valid descriptor has exactly one byte sequence.
void put_varint(std::string& out, std::uint32_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7F) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
}

constexpr char kMagic[4] = {'S', 'F', 'X', 'D'};
constexpr std::uint16_t kFixedVersion = 1, kCompactVersion = 2, kNewestVersion = 2;
constexpr std::uint16_t kBinary32 = 1;  // version 2 flag: values are IEEE binary32
constexpr std::size_t kHeader = 16, kPoint = 20, kLine = 12, kTrailer = 4, kCompactHeader = 8;

[[noreturn]] void corrupt(const std::string& what) { throw DataError("size function descriptor: " + what); }

// The nearest binary32 value, as a double. Through a volatile: GCC 12.2 at -O2 deletes the loop
// `for (auto& p : points) p.x = static_cast<float>(p.x);` as if the conversion were exact.
double to_binary32(double v) {
  volatile float f = static_cast<float>(v);
  return f;
}

// A value is stored as binary32 only when rounding keeps it a normal float (or zero): then the
// rounding error is at most 2^-24 |v|. Anything else keeps the whole descriptor in binary64.
bool fits_binary32(double v) {
  if (v == 0) return true;
  const double a = std::abs(v);
  return a >= static_cast<double>(std::numeric_limits<float>::min()) && std::isfinite(to_binary32(v));
}

bool all_fit_binary32(const SizeFunction& sf) {
  for (const auto& p : sf.cornerpoints)
    if (!fits_binary32(p.x) || !fits_binary32(p.y)) return false;
  for (const auto& l : sf.cornerlines)
    if (!fits_binary32(l.x)) return false;
  return true;
}

std::string encode_fixed(const SizeFunction& sf) {
  std::string out;
  out.reserve(kHeader + kPoint * sf.cornerpoints.size() + kLine * sf.cornerlines.size() + kTrailer);
  out.append(kMagic, 4);
  put_u16(out, kFixedVersion);
  put_u16(out, 0);
  put_u32(out, static_cast<std::uint32_t>(sf.cornerpoints.size()));
  put_u32(out, static_cast<std::uint32_t>(sf.cornerlines.size()));
  for (const auto& p : sf.cornerpoints) {
    put_f64(out, p.x);
    put_f64(out, p.y);
    put_u32(out, p.multiplicity);
  }
  for (const auto& l : sf.cornerlines) {
    put_f64(out, l.x);
    put_u32(out, l.multiplicity);
  }
  put_u32(out, crc32_of(out, out.size()));
  return out;
}

std::string encode_compact(const SizeFunction& sf, bool binary32) {
  const std::size_t width = binary32 ? 4 : 8;
  std::string out;
  out.reserve(kCompactHeader + 10 + (2 * width + 1) * sf.cornerpoints.size() + (width + 1) * sf.cornerlines.size() +
              kTrailer);
  out.append(kMagic, 4);
  put_u16(out, kCompactVersion);
  put_u16(out, binary32 ? kBinary32 : 0);
  put_varint(out, static_cast<std::uint32_t>(sf.cornerpoints.size()));
  put_varint(out, static_cast<std::uint32_t>(sf.cornerlines.size()));
  auto value = [&](double v) { binary32 ? put_f32(out, static_cast<float>(v)) : put_f64(out, v); };
  for (const auto& p : sf.cornerpoints) {
    value(p.x);
    value(p.y);
    put_varint(out, p.multiplicity);
  }
  for (const auto& l : sf.cornerlines) {
    value(l.x);
    put_varint(out, l.multiplicity);
  }
  put_u32(out, crc32_of(out, out.size()));
  return out;
}

// Reads the fields of a version-2 body between kCompactHeader and the trailer; `end` is where
// the trailer starts. Running out of bytes is reported as truncation.
class CompactReader {
 public:
  CompactReader(const std::string& bytes, std::size_t end, bool binary32)
      : bytes_(bytes), end_(end), binary32_(binary32) {}
  std::size_t position() const { return at_; }

  std::uint32_t varint(const char* what) {
    std::uint64_t v = 0;
    for (int shift = 0;; shift += 7) {
      need(1, what);
      const auto byte = static_cast<unsigned char>(bytes_[at_++]);
      v |= std::uint64_t(byte & 0x7F) << shift;
      if (!(byte & 0x80)) {
        if (shift > 0 && byte == 0) corrupt(std::string(what) + " is not in its shortest encoding");
        break;
      }
      if (shift == 28) corrupt(std::string(what) + " does not fit 32 bits");
    }
    if (v > std::numeric_limits<std::uint32_t>::max()) corrupt(std::string(what) + " does not fit 32 bits");
    return static_cast<std::uint32_t>(v);
  }

  double value(const char* what) {
    if (!binary32_) {
      need(8, what);
      const double d = get_f64(bytes_, at_);
      at_ += 8;
      return d;
    }
    need(4, what);
    const float f = get_f32(bytes_, at_);
    at_ += 4;
    if (std::fpclassify(f) == FP_SUBNORMAL)
      corrupt(std::string(what) + " is a subnormal binary32 value (the encoder stores such descriptors in binary64)");
    return static_cast<double>(f);
  }

 private:
  void need(std::size_t n, const char* what) {
    if (end_ - at_ < n) corrupt(std::string("truncated in ") + what);
  }
  const std::string& bytes_;
  std::size_t end_, at_ = kCompactHeader;
  bool binary32_;
};

bool negative_zero(double v) { return v == 0 && std::signbit(v); }

// The checks every decoded descriptor passes, whatever its version. The canonical form has no
// -0.0 (canonicalize turns it into +0.0), so every valid descriptor re-encodes to its own bytes.
void check_canonical(const SizeFunction& sf) {
  for (std::size_t i = 0; i < sf.cornerpoints.size(); ++i) {
    const Cornerpoint& p = sf.cornerpoints[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !(p.x < p.y))
      corrupt("cornerpoint " + std::to_string(i) + " is (" + show(p.x) + ", " + show(p.y) + "), expected finite x < y");
    if (negative_zero(p.x) || negative_zero(p.y))
      corrupt("cornerpoint " + std::to_string(i) + " holds -0, which the canonical form writes as 0");
    if (p.multiplicity == 0) corrupt("cornerpoint " + std::to_string(i) + " has multiplicity 0");
    if (i > 0) {
      const auto& q = sf.cornerpoints[i - 1];
      if (!(q.x < p.x || (q.x == p.x && q.y < p.y)))
        corrupt("cornerpoint " + std::to_string(i) + " is out of canonical order");
    }
  }
  for (std::size_t i = 0; i < sf.cornerlines.size(); ++i) {
    const Cornerline& l = sf.cornerlines[i];
    if (!std::isfinite(l.x)) corrupt("cornerline " + std::to_string(i) + " is at x = " + show(l.x));
    if (negative_zero(l.x))
      corrupt("cornerline " + std::to_string(i) + " is at -0, which the canonical form writes as 0");
    if (l.multiplicity == 0) corrupt("cornerline " + std::to_string(i) + " has multiplicity 0");
    if (i > 0 && !(sf.cornerlines[i - 1].x < l.x))
      corrupt("cornerline " + std::to_string(i) + " is out of canonical order");
  }
}

SizeFunction decode_fixed(const std::string& bytes) {
  const auto flags = static_cast<std::uint16_t>(get_le(bytes, 6, 2));
  if (flags != 0) corrupt("unknown flags " + std::to_string(flags) + " (expected 0)");
  if (bytes.size() < kHeader + kTrailer)
    corrupt("truncated: " + std::to_string(bytes.size()) + " bytes, the smallest valid version-1 descriptor has " +
            std::to_string(kHeader + kTrailer));
  const std::uint64_t points = get_le(bytes, 8, 4), lines = get_le(bytes, 12, 4);
  const std::uint64_t expected = kHeader + kPoint * points + kLine * lines + kTrailer;
  if (bytes.size() != expected)
    corrupt(std::string(bytes.size() < expected ? "truncated" : "trailing bytes") + ": header announces " +
            std::to_string(points) + " cornerpoints and " + std::to_string(lines) + " cornerlines (" +
            std::to_string(expected) + " bytes), found " + std::to_string(bytes.size()) + " bytes");
  const std::size_t crc_at = bytes.size() - kTrailer;
  const auto stored_crc = static_cast<std::uint32_t>(get_le(bytes, crc_at, 4));
  if (stored_crc != crc32_of(bytes, crc_at)) corrupt("checksum mismatch: the data is corrupt");

  SizeFunction sf;
  sf.cornerpoints.resize(points);
  sf.cornerlines.resize(lines);
  std::size_t at = kHeader;
  for (std::size_t i = 0; i < points; ++i, at += kPoint)
    sf.cornerpoints[i] = {get_f64(bytes, at), get_f64(bytes, at + 8),
                          static_cast<std::uint32_t>(get_le(bytes, at + 16, 4))};
  for (std::size_t i = 0; i < lines; ++i, at += kLine)
    sf.cornerlines[i] = {get_f64(bytes, at), static_cast<std::uint32_t>(get_le(bytes, at + 8, 4))};
  check_canonical(sf);
  return sf;
}

SizeFunction decode_compact(const std::string& bytes, bool& binary32) {
  const auto flags = static_cast<std::uint16_t>(get_le(bytes, 6, 2));
  if ((flags & ~kBinary32) != 0)
    corrupt("unknown flags " + std::to_string(flags) + " (version 2 knows only bit 0, binary32 values)");
  binary32 = (flags & kBinary32) != 0;
  if (bytes.size() < kCompactHeader + 2 + kTrailer)
    corrupt("truncated: " + std::to_string(bytes.size()) + " bytes, the smallest valid version-2 descriptor has " +
            std::to_string(kCompactHeader + 2 + kTrailer));
  // The checksum first: a damaged file then says so, instead of whatever its damage looks like.
  const std::size_t crc_at = bytes.size() - kTrailer;
  const auto stored_crc = static_cast<std::uint32_t>(get_le(bytes, crc_at, 4));
  if (stored_crc != crc32_of(bytes, crc_at)) corrupt("checksum mismatch: the data is corrupt or truncated");
  CompactReader in(bytes, crc_at, binary32);
  const std::uint32_t points = in.varint("the cornerpoint count"), lines = in.varint("the cornerline count");
  // Each entry takes at least 2 * width + 1 (resp. width + 1) bytes: refuse absurd counts before allocating.
  const std::uint64_t width = binary32 ? 4 : 8;
  const std::uint64_t least = (2 * width + 1) * std::uint64_t(points) + (width + 1) * std::uint64_t(lines);
  if (least > crc_at - in.position())
    corrupt("truncated: header announces " + std::to_string(points) + " cornerpoints and " + std::to_string(lines) +
            " cornerlines (at least " + std::to_string(in.position() + least + kTrailer) + " bytes), found " +
            std::to_string(bytes.size()) + " bytes");
  SizeFunction sf;
  sf.cornerpoints.resize(points);
  sf.cornerlines.resize(lines);
  for (auto& p : sf.cornerpoints) {
    p.x = in.value("a cornerpoint's x");
    p.y = in.value("a cornerpoint's y");
    p.multiplicity = in.varint("a cornerpoint's multiplicity");
  }
  for (auto& l : sf.cornerlines) {
    l.x = in.value("a cornerline's x");
    l.multiplicity = in.varint("a cornerline's multiplicity");
  }
  if (in.position() != crc_at)
    corrupt("trailing bytes: the entries end at byte " + std::to_string(in.position()) + ", the checksum at byte " +
            std::to_string(crc_at));
  check_canonical(sf);
  return sf;
}

}  // namespace

std::string to_diagram_text(const SizeFunction& sf) {
  // One line per unit of multiplicity: a 52-byte descriptor can ask for billions of lines.
  std::uint64_t lines = 0;
  for (const auto& p : sf.cornerpoints) lines += p.multiplicity;
  for (const auto& l : sf.cornerlines) lines += l.multiplicity;
  if (lines > kMaxDiagramTextLines)
    throw DataError("size function: its text form would have " + std::to_string(lines) +
                    " lines (one per cornerpoint or cornerline, counted with multiplicity), more than the " +
                    std::to_string(kMaxDiagramTextLines) +
                    " written as text; keep it binary (sfx diagram --to "
                    "exact or compact) or summarize it (sfx diagram --info)");
  std::string out;
  for (const auto& p : sf.cornerpoints) {
    std::string line;
    append_double(line, p.x);
    line += ' ';
    append_double(line, p.y);
    line += '\n';
    for (std::uint32_t k = 0; k < p.multiplicity; ++k) out += line;
  }
  for (const auto& l : sf.cornerlines) {
    std::string line;
    append_double(line, l.x);
    line += " inf\n";
    for (std::uint32_t k = 0; k < l.multiplicity; ++k) out += line;
  }
  return out;
}

SizeFunction parse_diagram_text(const std::string& text, const std::string& source_name) {
  SizeFunction sf;
  std::size_t line_no = 0, pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    // Editors on Windows save UTF-8 with a byte-order mark.
    if (line_no == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);

    std::vector<std::string> tokens;
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && is_space(line[i])) ++i;
      std::size_t j = i;
      while (j < line.size() && !is_space(line[j])) ++j;
      if (j > i) tokens.push_back(line.substr(i, j - i));
      i = j;
    }
    if (tokens.empty()) continue;

    const std::string where = source_name + ":" + std::to_string(line_no) + ": ";
    if (tokens.size() != 2)
      throw DataError(where + "expected two numbers 'birth death' per line, found " + std::to_string(tokens.size()) +
                      " fields" +
                      (tokens.size() == 3 ? " (files with a dimension column must be reduced to "
                                            "dimension 0 and the column removed)"
                                          : ""));
    double birth = 0, death = 0;
    for (int k = 0; k < 2; ++k) {
      bool out_of_range = false;
      if (parse_number(tokens[k], k == 0 ? birth : death, out_of_range)) continue;
      if (out_of_range)
        throw DataError(where + "'" + tokens[k] + "' (" + (k == 0 ? "birth" : "death") +
                        " column) is out of the range of a double (about 1e-308 to 1e308 in magnitude); "
                        "write inf for a cornerline's death, or rescale the values");
      throw DataError(where + "'" + tokens[k] + "' is not a number (" + (k == 0 ? "birth" : "death") +
                      " column; use digits, or inf for a cornerline's death)");
    }
    if (std::isnan(birth) || std::isnan(death)) throw DataError(where + "NaN is not a valid birth or death value");
    if (std::isinf(birth)) throw DataError(where + "birth is " + show(birth) + "; a size function's births are finite");
    if (death < birth)
      throw DataError(where + "death " + show(death) + " is below birth " + show(birth) +
                      "; a cornerpoint (x, y) needs x <= y");
    if (std::isinf(death))
      sf.cornerlines.push_back({birth, 1});
    else if (death > birth)
      sf.cornerpoints.push_back({birth, death, 1});
  }
  try {
    canonicalize(sf);
  } catch (const Error& e) {  // merged multiplicities beyond 2^32 - 1
    throw DataError(source_name + ": " + e.what());
  }
  return sf;
}

std::string encode_size_function(const SizeFunction& input, DescriptorEncoding encoding) {
  SizeFunction sf = input;
  canonicalize(sf);  // the formats store the canonical form only
  if (sf.cornerpoints.size() > std::numeric_limits<std::uint32_t>::max() ||
      sf.cornerlines.size() > std::numeric_limits<std::uint32_t>::max())
    throw DataError("size function descriptor: too many entries to encode");
  switch (encoding) {
    case DescriptorEncoding::exact:
      return encode_fixed(sf);
    case DescriptorEncoding::compact_exact:
      return encode_compact(sf, false);
    case DescriptorEncoding::compact_single:
      if (!all_fit_binary32(sf)) return encode_compact(sf, false);
      // Rounding is monotone, so x <= y survives; points that land on the diagonal or on each
      // other are dropped or merged by the canonical form.
      for (auto& p : sf.cornerpoints) {
        p.x = to_binary32(p.x);
        p.y = to_binary32(p.y);
      }
      for (auto& l : sf.cornerlines) l.x = to_binary32(l.x);
      canonicalize(sf);
      return encode_compact(sf, true);
  }
  throw Error("encode_size_function: unknown encoding " + std::to_string(static_cast<int>(encoding)));
}

SizeFunction decode_size_function(const std::string& bytes, DescriptorEncoding* encoding) {
  if (bytes.size() < 8)
    corrupt("truncated: " + std::to_string(bytes.size()) + " bytes, shorter than the 8-byte header");
  if (std::memcmp(bytes.data(), kMagic, 4) != 0)
    corrupt("wrong magic (expected \"SFXD\"): not an sfx size function descriptor");
  const auto version = static_cast<std::uint16_t>(get_le(bytes, 4, 2));
  if (version == kFixedVersion) {
    SizeFunction sf = decode_fixed(bytes);
    if (encoding) *encoding = DescriptorEncoding::exact;
    return sf;
  }
  if (version == kCompactVersion) {
    bool binary32 = false;
    SizeFunction sf = decode_compact(bytes, binary32);
    if (encoding) *encoding = binary32 ? DescriptorEncoding::compact_single : DescriptorEncoding::compact_exact;
    return sf;
  }
  corrupt("format version " + std::to_string(version) + ", this build reads versions 1 and 2" +
          (version > kNewestVersion ? " (written by a newer sfx; upgrade)" : ""));
}

bool is_binary_descriptor(const std::string& bytes) { return bytes.compare(0, 4, kMagic, 4) == 0; }

double compact_single_error_bound(const SizeFunction& input) {
  SizeFunction sf = input;
  canonicalize(sf);                       // what the encoder decides on: dropped entries do not force binary64
  if (!all_fit_binary32(sf)) return 0.0;  // stored losslessly in binary64
  double largest = 0;
  for (const auto& p : sf.cornerpoints) largest = std::max({largest, std::abs(p.x), std::abs(p.y)});
  for (const auto& l : sf.cornerlines) largest = std::max(largest, std::abs(l.x));
  return std::ldexp(largest, -24);
}

}  // namespace sfx
