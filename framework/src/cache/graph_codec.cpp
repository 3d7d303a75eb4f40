#include <sfx/cache/graph_codec.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include <zlib.h>

#include <sfx/error.hpp>
#include <sfx/skeletal_graph.hpp>  // check_skeletal_graph

#include "core/byte_order.hpp"
#include "core/crc32.hpp"

namespace sfx {

namespace {

constexpr char kMagic[4] = {'S', 'F', 'X', 'G'};
constexpr std::uint16_t kVersion = 1;
constexpr std::uint16_t kCompressed = 1;
constexpr std::size_t kHeader = 24, kTrailer = 4;
// Fixed part of the payload, of one arc and of one node (their lists empty).
constexpr std::size_t kFixed = 8 + 8 + 4 + 4 * 4, kArcFixed = 4 * 3 + 8 + 24 + 4,
                      kNodeFixed = 4 + 8 + 24 + 8 * 3 + 4 + 4 + 4 * 4;
// A run of region vertices: literal points, or a copy of consecutive points of an arc's polyline.
constexpr std::uint32_t kLiteral = 0xFFFFFFFFu;
constexpr std::size_t kRunFixed = 8;
// Deflate never expands more than 1032:1, so a larger declared size is corrupt.
constexpr std::uint64_t kMaxInflateRatio = 1032;

[[noreturn]] void corrupt(const std::string& what) { throw DataError("skeletal graph descriptor: " + what); }

using detail::crc32_of;

// Writes little-endian fields into a buffer sized in advance (the exact payload size is known).
class Writer {
 public:
  explicit Writer(char* out) : p_(out) {}
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void i32(int v) { le(static_cast<std::uint32_t>(v), 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void f64(double d) { le(detail::bits_of(d), 8); }
  void vec(const Vec3& v) {
    f64(v.x);
    f64(v.y);
    f64(v.z);
  }
  void bytes(const std::string& s) {
    std::memcpy(p_, s.data(), s.size());
    p_ += s.size();
  }

 private:
  void le(std::uint64_t v, int n) {
    detail::store_le(p_, v, n);
    p_ += n;
  }
  char* p_;
};

// Reads little-endian fields; every read is bounds-checked and names the byte it failed at.
class Reader {
 public:
  Reader(const char* data, std::size_t size) : data_(data), size_(size) {}
  std::uint32_t u32(const char* what) { return static_cast<std::uint32_t>(le(4, what)); }
  int i32(const char* what) { return static_cast<int>(static_cast<std::int32_t>(u32(what))); }
  double f64(const char* what) { return detail::double_from_bits(le(8, what)); }
  Vec3 vec(const char* what) {
    const double x = f64(what), y = f64(what), z = f64(what);
    return {x, y, z};
  }
  std::string bytes(std::size_t n, const char* what) {
    need(n, what);
    std::string s(data_ + at_, n);
    at_ += n;
    return s;
  }
  // A list length, refused when `count` elements of at least `element_bytes` each cannot fit in
  // what is left: the caller may then allocate `count` elements safely.
  std::uint32_t count(std::size_t element_bytes, const char* what) {
    const std::size_t start = at_;
    const std::uint32_t n = u32(what);
    if (std::uint64_t(n) * element_bytes > remaining())
      corrupt(std::string(what) + " " + std::to_string(n) + " at payload byte " + std::to_string(start) +
              " is out of range: the " + std::to_string(remaining()) + " bytes left hold at most " +
              std::to_string(remaining() / element_bytes));
    return n;
  }
  std::size_t remaining() const { return size_ - at_; }
  std::size_t position() const { return at_; }

 private:
  void need(std::size_t n, const char* what) {
    if (n > remaining())
      corrupt("truncated at payload byte " + std::to_string(at_) + " of " + std::to_string(size_) + " (reading " +
              what + ")");
  }
  std::uint64_t le(int n, const char* what) {
    need(static_cast<std::size_t>(n), what);
    const std::uint64_t v = detail::load_le(data_ + at_, n);
    at_ += static_cast<std::size_t>(n);
    return v;
  }
  const char* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string name(const char* kind, std::size_t i) { return std::string(kind) + " " + std::to_string(i); }

// Everything the decoder promises about its result, checked on both sides so that what encodes
// also decodes. `prefix` says which side; mesh vertex indices are bounded only when decoding.
void validate(const SkeletalGraph& g, std::size_t mesh_vertex_count, const std::string& prefix) {
  auto fail = [&](const std::string& what) { throw DataError(prefix + what); };
  if (!std::isfinite(g.f_min) || !std::isfinite(g.f_max) || !(g.f_min <= g.f_max))
    fail("the range of f [" + std::to_string(g.f_min) + ", " + std::to_string(g.f_max) + "] is not a finite interval");
  if (g.refinement_rounds < 0) fail("refinement_rounds is " + std::to_string(g.refinement_rounds));
  for (std::size_t i = 0; i < g.levels.size(); ++i) {
    if (!std::isfinite(g.levels[i])) fail(name("level", i) + " is not finite");
    if (i > 0 && !(g.levels[i - 1] < g.levels[i])) fail("levels are not strictly increasing at " + name("level", i));
  }
  for (std::size_t a = 0; a < g.arcs.size(); ++a) {
    const auto& arc = g.arcs[a];
    if (arc.level >= g.levels.size())
      fail(name("arc", a) + " is on level " + std::to_string(arc.level) + ", but there are only " +
           std::to_string(g.levels.size()) + " levels");
    if (!std::isfinite(arc.length) || !finite(arc.barycenter))
      fail(name("arc", a) + " has a non-finite length or barycenter");
    for (const auto& p : arc.polyline)
      if (!finite(p)) fail(name("arc", a) + " has a non-finite polyline point");
  }
  std::vector<std::pair<VertexId, NodeId>> owners;
  for (std::size_t n = 0; n < g.nodes.size(); ++n) {
    const auto& r = g.nodes[n];
    if (r.interval > g.levels.size())
      fail(name("node", n) + " is in interval " + std::to_string(r.interval) + ", but " +
           std::to_string(g.levels.size()) + " levels make only " + std::to_string(g.levels.size() + 1));
    if (!std::isfinite(r.area) || !finite(r.barycenter) || !std::isfinite(r.f_mean) || !std::isfinite(r.f_min) ||
        !std::isfinite(r.f_max))
      fail(name("node", n) + " has a non-finite area, barycenter or value of f");
    for (const auto& p : r.vertices)
      if (!finite(p)) fail(name("node", n) + " has a non-finite vertex");
    for (VertexId v : r.mesh_vertices) {
      if (v >= mesh_vertex_count)
        fail(name("node", n) + " contains mesh vertex " + std::to_string(v) + ", but the mesh has only " +
             std::to_string(mesh_vertex_count) + " vertices (was this graph built from another mesh?)");
      owners.emplace_back(v, NodeId(n));
    }
  }
  std::sort(owners.begin(), owners.end());
  for (std::size_t i = 1; i < owners.size(); ++i)
    if (owners[i].first == owners[i - 1].first)
      fail("mesh vertex " + std::to_string(owners[i].first) + " is listed twice (nodes " +
           std::to_string(owners[i - 1].second) + " and " + std::to_string(owners[i].second) + ")");
  try {
    check_skeletal_graph(g);
  } catch (const DataError& e) {
    fail(e.what());
  }
}

std::uint32_t checked_u32(std::size_t n, const char* what) {
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw DataError("cannot encode skeletal graph: " + std::string(what) + " " + std::to_string(n) +
                    " does not fit the format's 32-bit field");
  return static_cast<std::uint32_t>(n);
}

// A region's vertices as runs. After the mesh vertices come the contour points of its boundary
// arcs, which the arcs' polylines already hold: each maximal stretch equal (bit for bit) to
// consecutive polyline points becomes a copy, the rest literals. `budget` is how many points copies
// may still produce in the whole graph (twice the polyline points, what a built graph needs), the
// bound the decoder enforces so that a forged copy cannot multiply the data.
struct Run {
  std::uint32_t source;  // arc, or kLiteral
  std::uint32_t start;   // first polyline point (copy) or first region vertex (literal)
  std::uint32_t count;
};

struct PointKey {
  std::uint64_t x, y, z;
  bool operator==(const PointKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PointKeyHash {
  std::size_t operator()(const PointKey& k) const {
    std::uint64_t h = k.x * 0x9E3779B97F4A7C15ULL;
    h = (h ^ (h >> 29) ^ k.y) * 0xBF58476D1CE4E5B9ULL;
    h = (h ^ (h >> 31) ^ k.z) * 0x94D049BB133111EBULL;
    return static_cast<std::size_t>(h ^ (h >> 32));
  }
};
PointKey key_of(const Vec3& p) {
  PointKey k;
  std::memcpy(&k.x, &p.x, 8);
  std::memcpy(&k.y, &p.y, 8);
  std::memcpy(&k.z, &p.z, 8);
  return k;
}
bool same_bits(const Vec3& a, const Vec3& b) { return key_of(a) == key_of(b); }

std::vector<Run> vertex_runs(const SkeletalGraph& g, const Region& r, std::uint64_t& budget) {
  std::unordered_map<PointKey, std::pair<ArcId, std::uint32_t>, PointKeyHash> where;
  for (ArcId a : r.boundary) {
    const auto& line = g.arcs[a].polyline;
    checked_u32(line.size(), "polyline length");
    for (std::size_t i = 0; i < line.size(); ++i)
      where.emplace(key_of(line[i]), std::make_pair(a, static_cast<std::uint32_t>(i)));
  }
  std::vector<Run> runs;
  const std::size_t n = checked_u32(r.vertices.size(), "region vertex count");
  std::size_t j = 0;
  auto literal = [&](std::size_t at) {
    if (!runs.empty() && runs.back().source == kLiteral) {
      ++runs.back().count;
    } else {
      runs.push_back({kLiteral, static_cast<std::uint32_t>(at), 1});
    }
  };
  while (j < n) {
    const auto hit = budget > 0 ? where.find(key_of(r.vertices[j])) : where.end();
    if (hit == where.end()) {
      literal(j++);
      continue;
    }
    const auto& line = g.arcs[hit->second.first].polyline;
    std::uint32_t start = hit->second.second, count = 1;
    while (j + count < n && start + count < line.size() && count < budget &&
           same_bits(r.vertices[j + count], line[start + count]))
      ++count;
    runs.push_back({hit->second.first, start, count});
    budget -= count;
    j += count;
  }
  return runs;
}

std::string encode_payload(const SkeletalGraph& g) {
  std::size_t size = kFixed + 8 * g.levels.size();
  std::uint64_t budget = 0;
  for (const auto& arc : g.arcs) size += kArcFixed + 24 * arc.polyline.size(), budget += 2 * arc.polyline.size();
  std::vector<std::vector<Run>> runs(g.nodes.size());
  for (std::size_t n = 0; n < g.nodes.size(); ++n) {
    const auto& r = g.nodes[n];
    runs[n] = vertex_runs(g, r, budget);
    size += kNodeFixed + 4 * r.mesh_vertices.size() + 4 * r.boundary.size();
    for (const auto& run : runs[n]) size += kRunFixed + (run.source == kLiteral ? 24 * std::size_t(run.count) : 4);
  }
  for (const auto& w : g.warnings) size += 4 + w.size();

  std::string out(size, '\0');
  Writer w(&out[0]);
  w.f64(g.f_min);
  w.f64(g.f_max);
  w.i32(g.refinement_rounds);
  w.u32(checked_u32(g.levels.size(), "level count"));
  w.u32(checked_u32(g.nodes.size(), "node count"));
  w.u32(checked_u32(g.arcs.size(), "arc count"));
  w.u32(checked_u32(g.warnings.size(), "warning count"));
  for (double level : g.levels) w.f64(level);
  for (const auto& arc : g.arcs) {
    w.u32(static_cast<std::uint32_t>(arc.level));  // < levels.size(), checked by validate()
    w.u32(arc.lower);
    w.u32(arc.upper);
    w.f64(arc.length);
    w.vec(arc.barycenter);
    w.u32(checked_u32(arc.polyline.size(), "polyline length"));
    for (const auto& p : arc.polyline) w.vec(p);
  }
  for (std::size_t n = 0; n < g.nodes.size(); ++n) {
    const auto& r = g.nodes[n];
    w.u32(static_cast<std::uint32_t>(r.interval));  // <= levels.size(), checked by validate()
    w.f64(r.area);
    w.vec(r.barycenter);
    w.f64(r.f_mean);
    w.f64(r.f_min);
    w.f64(r.f_max);
    w.i32(r.euler_characteristic);
    w.i32(r.genus);
    w.u32(checked_u32(r.mesh_vertices.size(), "mesh vertex count"));
    for (VertexId v : r.mesh_vertices) w.u32(v);
    w.u32(checked_u32(r.boundary.size(), "boundary size"));
    for (ArcId a : r.boundary) w.u32(a);
    w.u32(checked_u32(r.vertices.size(), "region vertex count"));
    w.u32(static_cast<std::uint32_t>(runs[n].size()));  // <= vertices.size()
    for (const auto& run : runs[n]) {
      w.u32(run.source);
      w.u32(run.count);
      if (run.source == kLiteral) {
        for (std::uint32_t i = 0; i < run.count; ++i) w.vec(r.vertices[run.start + i]);
      } else {
        w.u32(run.start);
      }
    }
  }
  for (const auto& text : g.warnings) {
    w.u32(checked_u32(text.size(), "warning length"));
    w.bytes(text);
  }
  return out;
}

// Node n's vertices from their runs (see vertex_runs()); arcs are already decoded.
void decode_vertices(Reader& in, SkeletalGraph& g, std::size_t n, std::uint64_t& budget) {
  auto& r = g.nodes[n];
  const std::string node = name("node", n) + ": ";
  const std::size_t at = in.position();
  const std::uint32_t total = in.u32("a region vertex count");
  if (total > in.remaining() / 24 + budget)
    corrupt(node + "region vertex count " + std::to_string(total) + " at payload byte " + std::to_string(at) +
            " is out of range: the bytes left and the polylines hold at most " +
            std::to_string(in.remaining() / 24 + budget));
  r.vertices.reserve(total);
  const std::uint32_t runs = in.count(kRunFixed, "run count");
  for (std::uint32_t k = 0; k < runs; ++k) {
    const std::uint32_t source = in.u32("a run's source"), count = in.u32("a run's length");
    if (count == 0 || count > total - r.vertices.size())
      corrupt(node + "run " + std::to_string(k) + " of " + std::to_string(count) + " vertices, but only " +
              std::to_string(total - r.vertices.size()) + " of the " + std::to_string(total) + " remain");
    if (source == kLiteral) {
      for (std::uint32_t i = 0; i < count; ++i) r.vertices.push_back(in.vec("a region vertex"));
      continue;
    }
    const std::uint32_t start = in.u32("a run's first polyline point");
    if (source >= g.arcs.size())
      corrupt(node + "run " + std::to_string(k) + " copies from arc " + std::to_string(source) +
              ", but there are only " + std::to_string(g.arcs.size()) + " arcs");
    const auto& line = g.arcs[source].polyline;
    if (std::uint64_t(start) + count > line.size())
      corrupt(node + "run " + std::to_string(k) + " copies points " + std::to_string(start) + ".." +
              std::to_string(std::uint64_t(start) + count - 1) + " of arc " + std::to_string(source) +
              ", whose polyline has " + std::to_string(line.size()));
    if (count > budget)
      corrupt(node + "run " + std::to_string(k) +
              " copies more polyline points than a graph holds (each contour point belongs to two regions)");
    budget -= count;
    r.vertices.insert(r.vertices.end(), line.begin() + start, line.begin() + start + count);
  }
  if (r.vertices.size() != total)
    corrupt(node + "its runs give " + std::to_string(r.vertices.size()) + " vertices, the count says " +
            std::to_string(total));
}

SkeletalGraph decode_payload(const char* data, std::size_t size) {
  Reader in(data, size);
  SkeletalGraph g;
  g.f_min = in.f64("f_min");
  g.f_max = in.f64("f_max");
  g.refinement_rounds = in.i32("refinement_rounds");
  const std::uint32_t levels = in.u32("level count"), nodes = in.u32("node count"), arcs = in.u32("arc count"),
                      warnings = in.u32("warning count");
  const std::uint64_t least = 8 * std::uint64_t(levels) + kArcFixed * std::uint64_t(arcs) +
                              kNodeFixed * std::uint64_t(nodes) + 4 * std::uint64_t(warnings);
  if (least > in.remaining())
    corrupt("the header counts (" + std::to_string(levels) + " levels, " + std::to_string(nodes) + " nodes, " +
            std::to_string(arcs) + " arcs, " + std::to_string(warnings) + " warnings) need at least " +
            std::to_string(least) + " more bytes, the payload has " + std::to_string(in.remaining()));
  g.levels.resize(levels);
  for (auto& level : g.levels) level = in.f64("a level");
  g.arcs.resize(arcs);
  std::uint64_t budget = 0;  // points copies may still produce, as in vertex_runs()
  for (auto& arc : g.arcs) {
    arc.level = in.u32("an arc's level");
    arc.lower = in.u32("an arc's lower node");
    arc.upper = in.u32("an arc's upper node");
    arc.length = in.f64("an arc's length");
    arc.barycenter = in.vec("an arc's barycenter");
    arc.polyline.resize(in.count(24, "polyline length"));
    for (auto& p : arc.polyline) p = in.vec("a polyline point");
    budget += 2 * arc.polyline.size();
  }
  g.nodes.resize(nodes);
  for (std::size_t n = 0; n < g.nodes.size(); ++n) {
    auto& r = g.nodes[n];
    r.interval = in.u32("a node's interval");
    r.area = in.f64("a node's area");
    r.barycenter = in.vec("a node's barycenter");
    r.f_mean = in.f64("a node's f_mean");
    r.f_min = in.f64("a node's f_min");
    r.f_max = in.f64("a node's f_max");
    r.euler_characteristic = in.i32("a node's Euler characteristic");
    r.genus = in.i32("a node's genus");
    r.mesh_vertices.resize(in.count(4, "mesh vertex count"));
    for (auto& v : r.mesh_vertices) v = in.u32("a mesh vertex");
    r.boundary.resize(in.count(4, "boundary size"));
    for (auto& a : r.boundary) a = in.u32("a boundary arc");
    decode_vertices(in, g, n, budget);
  }
  g.warnings.resize(warnings);
  for (auto& text : g.warnings) text = in.bytes(in.count(1, "warning length"), "a warning");
  if (in.remaining() != 0)
    corrupt(std::to_string(in.remaining()) + " trailing bytes after the graph at payload byte " +
            std::to_string(in.position()));
  return g;
}

// zlib at its fastest level: graphs are mostly doubles, which the higher levels barely shrink
// further (on SHREC graphs level 6 gains < 2% for 1.5-4x the time). Empty if it fails.
std::string deflate(const char* data, std::size_t size) {
  uLongf length = compressBound(static_cast<uLong>(size));
  std::string out(length, '\0');
  if (compress2(reinterpret_cast<Bytef*>(&out[0]), &length, reinterpret_cast<const Bytef*>(data),
                static_cast<uLong>(size), Z_BEST_SPEED) != Z_OK)
    return {};  // out of memory: storing the payload uncompressed is still correct
  out.resize(length);
  return out;
}

// Whether `raw` is worth a full compression attempt: three windows of kSampleWindow bytes, centred
// at a quarter, half and three quarters of it (the whole of it when it is not larger than the three
// windows), deflated separately, shrink by at least a fifth. Deflating costs ~35 ms per MB, an
// order of magnitude more than encoding, and most graphs would shrink by less than a quarter.
constexpr std::size_t kSampleWindow = 16 * 1024;
bool worth_compressing(const std::string& raw) {
  std::size_t sampled = 0, packed = 0;
  auto sample = [&](std::size_t from, std::size_t size) {
    const std::string z = deflate(raw.data() + from, size);
    sampled += size;
    packed += z.empty() ? size : z.size();
  };
  if (raw.size() <= 3 * kSampleWindow) {
    sample(0, raw.size());
  } else {
    for (std::size_t k = 1; k <= 3; ++k) sample(raw.size() * k / 4 - kSampleWindow / 2, kSampleWindow);
  }
  return packed + sampled / 5 <= sampled;
}

std::string inflate_payload(const char* data, std::uint64_t stored, std::uint64_t size) {
  if (size > kMaxInflateRatio * stored + 64)
    corrupt("the header declares " + std::to_string(size) + " payload bytes, more than zlib can inflate from the " +
            std::to_string(stored) + " stored bytes");
  std::string out(static_cast<std::size_t>(size), '\0');
  uLongf produced = static_cast<uLongf>(size);
  uLong consumed = static_cast<uLong>(stored);
  const int rc =
      uncompress2(reinterpret_cast<Bytef*>(&out[0]), &produced, reinterpret_cast<const Bytef*>(data), &consumed);
  if (rc != Z_OK || produced != size || consumed != stored)
    corrupt("the compressed payload does not inflate to the declared " + std::to_string(size) + " bytes (zlib: " +
            (rc == Z_OK ? std::string("ok, ") + std::to_string(produced) + " bytes from " + std::to_string(consumed) +
                              " of " + std::to_string(stored)
                        : std::string(zError(rc))) +
            ")");
  return out;
}

std::uint64_t get_le(const std::string& in, std::size_t at, int n) { return detail::load_le(in.data() + at, n); }

}  // namespace

std::string encode_skeletal_graph(const SkeletalGraph& graph) {
  validate(graph, std::numeric_limits<std::size_t>::max(), "cannot encode skeletal graph: ");
  const std::string raw = encode_payload(graph);
  const std::string packed = worth_compressing(raw) ? deflate(raw.data(), raw.size()) : std::string();
  const bool compress = !packed.empty() && packed.size() + raw.size() / 4 <= raw.size();
  const std::string& stored = compress ? packed : raw;

  std::string out(kHeader + stored.size() + kTrailer, '\0');
  Writer w(&out[0]);
  w.bytes(std::string(kMagic, 4));
  w.u16(kVersion);
  w.u16(compress ? kCompressed : 0);
  w.u64(raw.size());
  w.u64(stored.size());
  w.bytes(stored);
  w.u32(crc32_of(out.data(), kHeader + stored.size()));
  return out;
}

SkeletalGraph decode_skeletal_graph(const std::string& bytes, std::size_t mesh_vertex_count) {
  if (bytes.size() < kHeader + kTrailer)
    corrupt("truncated: " + std::to_string(bytes.size()) + " bytes, the header and checksum alone take " +
            std::to_string(kHeader + kTrailer));
  if (std::memcmp(bytes.data(), kMagic, 4) != 0)
    corrupt("wrong magic (expected \"SFXG\"): not an sfx skeletal graph descriptor");
  const auto version = static_cast<std::uint16_t>(get_le(bytes, 4, 2));
  if (version != kVersion)
    corrupt("format version " + std::to_string(version) + ", this build reads version " + std::to_string(kVersion) +
            (version > kVersion ? " (written by a newer sfx; upgrade or clear the cache)" : ""));
  const auto flags = static_cast<std::uint16_t>(get_le(bytes, 6, 2));
  if ((flags & ~kCompressed) != 0) corrupt("unknown flags " + std::to_string(flags) + " (expected 0 or 1)");
  const std::uint64_t size = get_le(bytes, 8, 8), stored = get_le(bytes, 16, 8);
  const std::uint64_t available = bytes.size() - kHeader - kTrailer;
  if (stored != available)
    corrupt(std::string(stored > available ? "truncated" : "trailing bytes") + ": the header announces " +
            std::to_string(stored) + " stored payload bytes (" +
            (stored > available ? "more than the " + std::to_string(available) + " present"
                                : std::to_string(kHeader + stored + kTrailer) + " bytes in all") +
            "), found " + std::to_string(bytes.size()) + " bytes");
  if (!(flags & kCompressed) && size != stored)
    corrupt("uncompressed payload of " + std::to_string(stored) + " bytes, but the header declares " +
            std::to_string(size));
  const std::size_t crc_at = bytes.size() - kTrailer;
  if (static_cast<std::uint32_t>(get_le(bytes, crc_at, 4)) != crc32_of(bytes.data(), crc_at))
    corrupt("checksum mismatch: the data is corrupt");

  const char* payload = bytes.data() + kHeader;
  SkeletalGraph graph;
  if (flags & kCompressed) {
    const std::string raw = inflate_payload(payload, stored, size);
    graph = decode_payload(raw.data(), raw.size());
  } else {
    graph = decode_payload(payload, static_cast<std::size_t>(stored));
  }
  validate(graph, mesh_vertex_count, "skeletal graph descriptor: ");
  return graph;
}

}  // namespace sfx
