// The skeletal-graph codec on analytic shapes: bit-exact round trips, φ unchanged, every truncation
// and random corruption refused or harmless, no allocation from a forged count, specific messages.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <zlib.h>

#include <sfx/cache/graph_codec.hpp>
#include <sfx/error.hpp>
#include <sfx/geometry/mesh_context.hpp>
#include <sfx/graph/skeleton.hpp>

#include "allocation_probe.hpp"
#include "graph_codec_test_util.hpp"
#include "support/shapes.hpp"

using namespace sfx;
using namespace sfx_codec_test;
namespace t = sfx::testing;

namespace {

struct Case {
  std::string name;
  TriangleMesh mesh;
  ScalarField f;
  SkeletonSettings settings;
  SkeletalGraph graph;
};

Case make_case(std::string name, TriangleMesh mesh, ScalarField f, SkeletonSettings settings = {}) {
  Case c{std::move(name), std::move(mesh), std::move(f), std::move(settings), {}};
  c.graph = build_skeletal_graph(c.mesh, c.f, c.settings);
  return c;
}

SkeletonSettings with_levels(int levels) {
  SkeletonSettings s;
  s.levels = levels;
  return s;
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all = [] {
    std::vector<Case> v;
    auto sphere = t::icosphere(3);
    v.push_back(make_case("icosphere height", sphere, t::height_field(sphere, {0.3, 0.2, 1})));
    auto torus = t::torus(1.0, 0.4, 48, 24);
    v.push_back(make_case("torus height along x", torus, t::height_field(torus, {1, 0, 0})));
    auto chain = t::genus_surface(2, 0.1);
    v.push_back(
        make_case("genus-2 height along z, 4 levels", chain, t::height_field(chain, {0, 0, 1}), with_levels(4)));
    // One level beside the hole leaves the handle inside one region: kept (unrefined) or refined away.
    SkeletonSettings beside_hole;
    beside_hole.explicit_levels = {1.2};
    v.push_back(make_case("torus one level, refined", torus, t::height_field(torus, {1, 0, 0}), beside_hole));
    beside_hole.refine = false;
    v.push_back(make_case("torus one level, unrefined", torus, t::height_field(torus, {1, 0, 0}), beside_hole));
    auto star = t::star(5, 0.06);
    v.push_back(make_case("star distance", star, t::distance_field(star, {0, 0, 0})));
    SkeletonSettings explicit_levels;
    explicit_levels.explicit_levels = {-1.2, -0.1, 0.0, 0.9};
    auto capsule = t::capsule(0.5, 2.0, 24, 6, 10);
    v.push_back(make_case("capsule explicit levels", capsule, t::height_field(capsule, {0, 0, 1}), explicit_levels));
    auto small = t::icosphere(1);
    ScalarField constant;
    constant.values.assign(small.vertex_count(), 0.25);
    v.push_back(make_case("constant field", small, constant));
    // Values a text or float encoding would lose: -0, subnormals, extremes; text with NULs and UTF-8.
    Case special = make_case("special values", sphere, t::height_field(sphere, {0, 0, 1}), with_levels(3));
    special.graph.nodes[0].barycenter.x = -0.0;
    special.graph.nodes[0].f_mean = std::numeric_limits<double>::denorm_min();
    special.graph.arcs[0].polyline[0].y = -std::numeric_limits<double>::max();
    special.graph.arcs[0].length = std::numeric_limits<double>::min();
    special.graph.warnings.push_back(std::string("nul\0byte \xc3\xa9\xe2\x82\xac", 15));
    special.graph.warnings.push_back("");
    v.push_back(std::move(special));
    // A region listing its contour many times over: more than copies may produce (twice the
    // polyline points of the graph), so the encoder must fall back to literal points.
    Case repeated = make_case("repeated contour points", sphere, t::height_field(sphere, {0, 0, 1}), with_levels(3));
    std::size_t polyline_points = 0;
    for (const auto& arc : repeated.graph.arcs) polyline_points += arc.polyline.size();
    auto& region = repeated.graph.nodes[repeated.graph.arcs[0].lower];
    for (std::size_t k = 0; k * repeated.graph.arcs[0].polyline.size() <= 2 * polyline_points; ++k)
      region.vertices.insert(region.vertices.end(), repeated.graph.arcs[0].polyline.begin(),
                             repeated.graph.arcs[0].polyline.end());
    v.push_back(std::move(repeated));
    return v;
  }();
  return all;
}

// Vertices of the mesh of small_graph() (icosphere(1): 12 + 30 edge midpoints).
constexpr std::size_t kSmallVertices = 42;
SkeletalGraph small_graph() {
  const auto mesh = t::icosphere(1);
  REQUIRE(mesh.vertex_count() == kSmallVertices);
  return build_skeletal_graph(mesh, t::height_field(mesh, {0, 0, 1}), with_levels(3));
}

// The checksum recomputed after editing a container's header.
void recrc(std::string& bytes) {
  const std::size_t at = bytes.size() - 4;
  set_u32(bytes, at,
          static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(at))));
}

// Payload offsets, walked from the documented layout (graph_codec.hpp).
constexpr std::size_t kLevelsAt = 36;
std::size_t first_arc_at(const std::string& payload) { return kLevelsAt + 8 * std::size_t(get_u32(payload, 20)); }
std::size_t first_node_at(const std::string& payload) {
  std::size_t at = first_arc_at(payload);
  for (std::uint32_t a = 0; a < get_u32(payload, 28); ++a) at += 48 + 24 * std::size_t(get_u32(payload, at + 44));
  return at;
}

// Where node n's vertex count V sits, and where its runs end.
std::size_t node_at(const std::string& payload, std::uint32_t n);
std::size_t vertex_count_at(const std::string& payload, std::size_t node) {
  const std::size_t boundary = node + 72 + 4 * std::size_t(get_u32(payload, node + 68));
  return boundary + 4 + 4 * std::size_t(get_u32(payload, boundary));
}
std::size_t runs_end(const std::string& payload, std::size_t node) {
  std::size_t at = vertex_count_at(payload, node) + 4;
  const std::uint32_t runs = get_u32(payload, at);
  at += 4;
  for (std::uint32_t k = 0; k < runs; ++k) {
    const std::uint32_t source = get_u32(payload, at), count = get_u32(payload, at + 4);
    at += 8 + (source == 0xFFFFFFFFu ? 24 * std::size_t(count) : 4);
  }
  return at;
}
std::size_t node_at(const std::string& payload, std::uint32_t n) {
  std::size_t at = first_node_at(payload);
  for (std::uint32_t i = 0; i < n; ++i) at = runs_end(payload, at);
  return at;
}

template <class F>
std::string data_error_of(F f) {
  try {
    f();
  } catch (const DataError& e) {
    return e.what();
  }
  return "<no DataError>";
}

}  // namespace

TEST_CASE("round trips are bit-exact and re-encode to the same bytes", "[graph_codec]") {
  bool warned = false, refined = false, handle_left = false;
  for (const auto& c : cases()) {
    INFO(c.name);
    const std::string bytes = encode_skeletal_graph(c.graph);
    const SkeletalGraph back = decode_skeletal_graph(bytes, c.mesh.vertex_count());
    CHECK(first_difference(c.graph, back) == "");
    CHECK(structural_problem(back, c.mesh.vertex_count()) == "");
    CHECK(encode_skeletal_graph(back) == bytes);
    CHECK(connected_components(back) == connected_components(c.graph));
    CHECK(independent_cycles(back) == independent_cycles(c.graph));
    warned |= !c.graph.warnings.empty();
    refined |= c.graph.refinement_rounds > 0;
    for (const auto& r : c.graph.nodes) handle_left |= r.genus > 0;
  }
  // The cases exercise every optional part of a graph.
  CHECK(warned);
  CHECK(refined);
  CHECK(handle_left);
  for (const auto& c : cases())
    if (c.name == "special values")
      CHECK(std::signbit(
          decode_skeletal_graph(encode_skeletal_graph(c.graph), c.mesh.vertex_count()).nodes[0].barycenter.x));
}

TEST_CASE("every measuring plugin gives bit-identical phi on the decoded graph", "[graph_codec]") {
  for (const auto& c : cases()) {
    if (c.name == "special values") continue;  // hand-edited: a box at -max is not a graph of its mesh
    INFO(c.name);
    const SkeletalGraph back = decode_skeletal_graph(encode_skeletal_graph(c.graph), c.mesh.vertex_count());
    const LazyMeshContext context(c.mesh);
    const auto before = all_measures(c.mesh, c.f, c.graph, &context);
    const auto after = all_measures(c.mesh, c.f, back, &context);
    REQUIRE(before.size() >= 12);
    REQUIRE(after.size() == before.size());
    for (std::size_t i = 0; i < before.size(); ++i) {
      INFO(before[i].first);
      REQUIRE(before[i].second.size() == c.graph.node_count());
      REQUIRE(after[i].second.size() == before[i].second.size());
      for (std::size_t n = 0; n < before[i].second.size(); ++n)
        CHECK(std::memcmp(&before[i].second[n], &after[i].second[n], sizeof(double)) == 0);
    }
  }
}

TEST_CASE("contour points are stored once, as copies from the polylines", "[graph_codec]") {
  for (const auto& c : cases()) {
    INFO(c.name);
    const std::string payload = payload_of(encode_skeletal_graph(c.graph));
    // The payload with every region vertex written out (one literal run per node).
    std::size_t naive = 36 + 8 * c.graph.levels.size(), polyline_points = 0;
    for (const auto& arc : c.graph.arcs) naive += 48 + 24 * arc.polyline.size(), polyline_points += arc.polyline.size();
    for (const auto& r : c.graph.nodes)
      naive += 84 + 4 * r.mesh_vertices.size() + 4 * r.boundary.size() + (r.vertices.empty() ? 0 : 8) +
               24 * r.vertices.size();
    for (const auto& w : c.graph.warnings) naive += 4 + w.size();
    // Each contour point is in the vertex list of at least one of its two regions, where a copy
    // replaces its 24 bytes; allow a 12-byte run header per node.
    CHECK(payload.size() + 24 * polyline_points <= naive + 12 * c.graph.node_count() * (polyline_points > 0));
  }
}

TEST_CASE("a truncation at any byte throws DataError", "[graph_codec]") {
  const SkeletalGraph g = small_graph();
  const std::string bytes = encode_skeletal_graph(g);
  const std::string payload = payload_of(bytes);
  REQUIRE(payload.size() > 500);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::string what = data_error_of([&] { decode_skeletal_graph(bytes.substr(0, n), kSmallVertices); });
    INFO("cut at " << n << ": " << what);
    CHECK(what.find("truncated") != std::string::npos);
  }
  // The same cuts inside the payload, resealed with a valid checksum: the parser itself must stop.
  for (bool compress : {false, true}) {
    for (std::size_t n = 0; n < payload.size(); ++n) {
      const std::string what =
          data_error_of([&] { decode_skeletal_graph(seal(payload.substr(0, n), compress), kSmallVertices); });
      INFO("payload cut at " << n << ", compressed " << compress << ": " << what);
      CHECK(what.rfind("skeletal graph descriptor: ", 0) == 0);
    }
  }
  CHECK(first_difference(decode_skeletal_graph(seal(payload, true), kSmallVertices), g) == "");
}

TEST_CASE("random byte flips throw DataError or decode to a valid graph", "[graph_codec]") {
  const SkeletalGraph g = small_graph();
  const std::string bytes = encode_skeletal_graph(g);
  const std::string payload = payload_of(bytes);
  std::mt19937_64 rng(20261212);
  // `target` is corrupted, then wrapped by `wrap` (which may reseal it with a valid checksum) and decoded.
  int threw = 0, decoded = 0;
  auto trial = [&](const std::string& target, const std::function<std::string(const std::string&)>& wrap) {
    std::string b = target;
    const int flips = 1 + int(rng() % 4);
    for (int k = 0; k < flips; ++k) b[rng() % b.size()] ^= static_cast<char>(1 + rng() % 255);
    try {
      const SkeletalGraph r = decode_skeletal_graph(wrap(b), kSmallVertices);
      const std::string problem = structural_problem(r, kSmallVertices);
      INFO(problem);
      CHECK(problem == "");
      ++decoded;
    } catch (const DataError&) {
      ++threw;
    } catch (const std::exception& e) {
      FAIL("not a DataError: " << e.what());
    }
  };
  const std::string sealed = seal(payload, true);
  const std::string stream = sealed.substr(24, sealed.size() - 28);
  const auto as_is = [](const std::string& b) { return b; };
  const auto resealed = [](const std::string& b) { return seal(b); };
  // A flipped zlib stream in a container declaring the original size, with a valid checksum.
  const auto restreamed = [&](const std::string& b) {
    std::string out = seal(b);
    out[6] = 1;
    set_u64(out, 8, payload.size());
    recrc(out);
    return out;
  };
  int counts[3][2];
  const std::pair<const std::string*, std::function<std::string(const std::string&)>> modes[3] = {
      {&bytes, as_is}, {&payload, resealed}, {&stream, restreamed}};
  const int trials[3] = {2000, 4000, 1000};
  for (int m = 0; m < 3; ++m) {
    threw = decoded = 0;
    for (int i = 0; i < trials[m]; ++i) trial(*modes[m].first, modes[m].second);
    counts[m][0] = threw;
    counts[m][1] = decoded;
  }
  CHECK(counts[0][0] == 2000);  // the checksum catches every one of these
  // With a valid checksum the parser and the validation decide: some flips hit counts or ids
  // (refused), others only coordinates (a different but valid graph).
  CHECK(counts[1][0] > 100);
  CHECK(counts[1][1] > 100);
  WARN("flips: sealed " << counts[0][0] << " refused, " << counts[0][1] << " valid; resealed payload " << counts[1][0]
                        << " refused, " << counts[1][1] << " valid; resealed zlib stream " << counts[2][0]
                        << " refused, " << counts[2][1] << " valid");
}

TEST_CASE("a huge count or declared size is refused without a large allocation", "[graph_codec]") {
  const std::string payload = payload_of(encode_skeletal_graph(small_graph()));
  struct Forgery {
    const char* name;
    std::string bytes;
    const char* message;
  };
  std::vector<Forgery> forgeries;
  auto forge_u32 = [&](const char* name, std::size_t at, std::uint32_t v, const char* message) {
    std::string p = payload;
    set_u32(p, at, v);
    forgeries.push_back({name, seal(p), message});
  };
  forge_u32("level count", 20, 0xFFFFFFFFu, "need at least");
  forge_u32("node count", 24, 0xFFFFFFFFu, "need at least");
  forge_u32("arc count", 28, 0x7FFFFFFFu, "need at least");
  forge_u32("warning count", 32, 0xFFFFFFFFu, "need at least");
  forge_u32("polyline length", first_arc_at(payload) + 44, 0xFFFFFFFFu, "polyline length 4294967295");
  forge_u32("mesh vertex count", first_node_at(payload) + 68, 0x40000000u, "mesh vertex count");
  {
    std::string b = seal(payload, true);
    set_u64(b, 8, std::uint64_t(1) << 40);  // declared uncompressed size: 1 TiB
    recrc(b);
    forgeries.push_back({"inflated size", b, "more than zlib can inflate"});
  }
  {
    std::string b = seal(payload);
    set_u64(b, 16, std::numeric_limits<std::uint64_t>::max());
    recrc(b);
    forgeries.push_back({"stored size", b, "truncated"});
  }
  {
    // Node 0 (a minimum: its vertices are its mesh vertices, then the contour of its one arc)
    // rewritten to copy that arc's whole polyline `copies` times.
    const std::size_t node0 = first_node_at(payload), v_at = vertex_count_at(payload, node0);
    const std::uint32_t arc = get_u32(payload, node0 + 72 + 4 * std::size_t(get_u32(payload, node0 + 68)) + 4);
    std::size_t arc_at = first_arc_at(payload), polyline_points = 0;
    std::uint32_t length = 0;
    for (std::uint32_t a = 0; a < get_u32(payload, 28); ++a) {
      const std::uint32_t k = get_u32(payload, arc_at + 44);
      if (a == arc) length = k;
      polyline_points += k;
      arc_at += 48 + 24 * std::size_t(k);
    }
    REQUIRE(length > 0);
    auto copying = [&](std::uint32_t copies, std::uint32_t declared) {
      std::string p = payload.substr(0, v_at);
      p.append(8, '\0');
      set_u32(p, v_at, declared);
      set_u32(p, v_at + 4, copies);
      for (std::uint32_t k = 0; k < copies; ++k) {
        const std::size_t at = p.size();
        p.append(12, '\0');
        set_u32(p, at, arc);
        set_u32(p, at + 4, length);
      }
      return seal(p + payload.substr(runs_end(payload, node0)));
    };
    const auto over = static_cast<std::uint32_t>(2 * polyline_points / length + 1);
    forgeries.push_back({"copies beyond the polylines", copying(over, over * length), "copies more polyline points"});
    forgeries.push_back({"vertex count beyond the copies", copying(1, 0xFFFFFFFFu), "region vertex count 4294967295"});
    forgeries.push_back({"copy too short for its count", copying(1, length + 1), "vertices, the count says"});
    // Valid as it stands: one copy of the polyline (a different but consistent graph).
    CHECK(decode_skeletal_graph(copying(1, length), kSmallVertices).nodes[0].vertices.size() == length);
  }
  for (const auto& f : forgeries) {
    INFO(f.name);
    start_allocation_probe();
    const std::string what = data_error_of([&] { decode_skeletal_graph(f.bytes, kSmallVertices); });
    const std::size_t peak = stop_allocation_probe();
    INFO(what);
    CHECK(what.find(f.message) != std::string::npos);
    CHECK(peak <= 16 * f.bytes.size());
  }
}

TEST_CASE("malformed input gets a message saying what is wrong", "[graph_codec]") {
  const SkeletalGraph g = small_graph();
  const std::string bytes = encode_skeletal_graph(g);
  const std::string payload = payload_of(bytes);
  auto decode = [&](const std::string& b, std::size_t vertices = kSmallVertices) {
    return data_error_of([&] { decode_skeletal_graph(b, vertices); });
  };
  auto edited = [&](std::size_t at, char value) {
    std::string b = bytes;
    b[at] = value;
    return b;
  };
  CHECK(decode(edited(0, 'X')).find("wrong magic") != std::string::npos);
  CHECK(decode(edited(4, 2)).find("format version 2, this build reads version 1 (written by a newer sfx") !=
        std::string::npos);
  CHECK(decode(edited(6, 4)).find("unknown flags 4") != std::string::npos);
  CHECK(decode(edited(30, static_cast<char>(bytes[30] ^ 1))).find("checksum mismatch") != std::string::npos);
  CHECK(decode(bytes + '\0').find("trailing bytes") != std::string::npos);
  CHECK(decode(seal(payload + "x")).find("1 trailing bytes after the graph") != std::string::npos);
  {
    std::string b = seal(payload, true);
    set_u64(b, 8, payload.size() + 1);
    recrc(b);
    CHECK(decode(b).find("does not inflate to the declared") != std::string::npos);
    b = seal(payload);
    set_u64(b, 8, payload.size() - 1);
    recrc(b);
    CHECK(decode(b).find("uncompressed payload") != std::string::npos);
  }
  // A graph of another (larger) mesh.
  CHECK(decode(bytes, kSmallVertices - 1)
            .find("mesh vertex " + std::to_string(kSmallVertices - 1) + ", but the mesh has only") !=
        std::string::npos);

  auto forged = [&](std::size_t at, std::uint32_t v) {
    std::string p = payload;
    set_u32(p, at, v);
    return decode(seal(p));
  };
  const std::uint32_t levels = get_u32(payload, 20), nodes = get_u32(payload, 24), arcs = get_u32(payload, 28);
  const std::size_t arc0 = first_arc_at(payload), node0 = first_node_at(payload);
  CHECK(forged(arc0, levels).find("arc 0 is on level " + std::to_string(levels)) != std::string::npos);
  CHECK(forged(arc0 + 4, nodes).find("arc 0 joins nodes " + std::to_string(nodes)) != std::string::npos);
  CHECK(forged(node0, levels + 1).find("node 0 is in interval") != std::string::npos);
  // Node 0's first boundary arc: after its fixed part and its mesh vertices.
  const std::size_t boundary0 = node0 + 76 + 4 * std::size_t(get_u32(payload, node0 + 68));
  REQUIRE(get_u32(payload, boundary0 - 4) > 0);
  CHECK(forged(boundary0, arcs).find("node 0 lists boundary arc " + std::to_string(arcs)) != std::string::npos);
  {
    // Node 0's runs: the first is a literal (its mesh vertices); find a copy in some node.
    const std::size_t v0 = vertex_count_at(payload, node0);
    CHECK(forged(v0 + 8 + 4, 0).find("node 0: run 0 of 0 vertices") != std::string::npos);
    CHECK(forged(v0 + 4, 0xFFFFFFFFu).find("run count 4294967295") != std::string::npos);
    std::size_t copy_at = 0;
    for (std::uint32_t n = 0; n < nodes && copy_at == 0; ++n) {
      const std::size_t node = node_at(payload, n);
      std::size_t at = vertex_count_at(payload, node) + 8;
      for (std::uint32_t k = 0; k < get_u32(payload, at - 4) && copy_at == 0; ++k) {
        if (get_u32(payload, at) != 0xFFFFFFFFu) copy_at = at;
        at += 8 + (get_u32(payload, at) == 0xFFFFFFFFu ? 24 * std::size_t(get_u32(payload, at + 4)) : 4);
      }
    }
    REQUIRE(copy_at > 0);
    CHECK(forged(copy_at, arcs).find("copies from arc " + std::to_string(arcs) + ", but there are only") !=
          std::string::npos);
    CHECK(forged(copy_at + 8, 0xFFFFFFF0u).find("copies points 4294967280..") != std::string::npos);
  }
  {
    std::string p = payload;
    set_f64(p, kLevelsAt, std::nan(""));
    CHECK(decode(seal(p)).find("level 0 is not finite") != std::string::npos);
    p = payload;
    set_f64(p, kLevelsAt + 8, -1e300);
    CHECK(decode(seal(p)).find("not strictly increasing at level 1") != std::string::npos);
  }

  // The encoder refuses what the decoder would refuse.
  SkeletalGraph bad = g;
  bad.nodes[1].area = std::numeric_limits<double>::infinity();
  CHECK(data_error_of([&] { encode_skeletal_graph(bad); }).find("cannot encode skeletal graph: node 1") !=
        std::string::npos);
  bad = g;
  REQUIRE_FALSE(bad.nodes[0].mesh_vertices.empty());
  bad.nodes[1].mesh_vertices.push_back(bad.nodes[0].mesh_vertices.front());
  CHECK(
      data_error_of([&] {
        encode_skeletal_graph(bad);
      }).find("mesh vertex " + std::to_string(g.nodes[0].mesh_vertices.front()) + " is listed twice (nodes 0 and 1)") !=
      std::string::npos);
}

// The rule of graph_codec.hpp, written from its description.
bool sample_shrinks_by_a_fifth(const std::string& payload) {
  const std::size_t window = 16 * 1024;
  std::size_t sampled = 0, packed = 0;
  if (payload.size() <= 3 * window) {
    sampled = payload.size(), packed = deflated_size(payload);
  } else {
    for (std::size_t k = 1; k <= 3; ++k) {
      sampled += window;
      packed += deflated_size(payload.substr(payload.size() * k / 4 - window / 2, window));
    }
  }
  return 5 * packed <= 4 * sampled;
}

TEST_CASE("the payload is compressed exactly when a sample and then the whole shrink enough", "[graph_codec]") {
  SkeletalGraph repetitive = small_graph();
  repetitive.warnings.assign(4000, "region 7 keeps a handle after 8 refinement rounds");
  SkeletalGraph noisy = small_graph();
  std::mt19937_64 rng(7);
  std::string noise(200000, '\0');
  for (auto& ch : noise) ch = static_cast<char>(rng());
  noisy.warnings.push_back(noise);
  // Compressible only outside the sampled windows: the sample says no, so it stays uncompressed.
  SkeletalGraph hidden = small_graph();
  hidden.warnings.assign(1, std::string(60000, 'a'));
  hidden.warnings.push_back(noise.substr(0, 180000));
  hidden.warnings.push_back(std::string(60000, 'b'));

  std::vector<const SkeletalGraph*> graphs{&repetitive, &noisy, &hidden};
  for (const auto& c : cases()) graphs.push_back(&c.graph);
  int compressed = 0, plain = 0;
  for (const SkeletalGraph* g : graphs) {
    const std::string bytes = encode_skeletal_graph(*g);
    const std::string payload = payload_of(bytes);
    const bool pays = sample_shrinks_by_a_fifth(payload) && deflated_size(payload) * 4 <= payload.size() * 3;
    CHECK(is_compressed(bytes) == pays);
    CHECK(bytes.size() == 28 + (pays ? deflated_size(payload) : payload.size()));
    (pays ? compressed : plain)++;
  }
  CHECK(is_compressed(encode_skeletal_graph(repetitive)));
  CHECK_FALSE(is_compressed(encode_skeletal_graph(noisy)));
  const std::string hidden_payload = payload_of(encode_skeletal_graph(hidden));
  CHECK(deflated_size(hidden_payload) * 4 <= hidden_payload.size() * 3);  // would have paid
  CHECK_FALSE(sample_shrinks_by_a_fifth(hidden_payload));
  CHECK_FALSE(is_compressed(encode_skeletal_graph(hidden)));
  CHECK(compressed >= 1);
  CHECK(plain >= 1);
}
