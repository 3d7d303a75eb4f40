#include "graph_codec_test_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <zlib.h>

#include <sfx/core/registry.hpp>
#include <sfx/params.hpp>
#include <sfx/plugin.hpp>

namespace sfx::testing {
void register_builtin_plugins(sfx::Registrar& registrar);
}

namespace sfx_codec_test {

using namespace sfx;

namespace {

std::uint64_t bits(double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, sizeof v);
  return v;
}
bool same(double a, double b) { return bits(a) == bits(b); }
bool same(const Vec3& a, const Vec3& b) { return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z); }
bool same(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}
bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::uint64_t get_le(const std::string& s, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t(static_cast<unsigned char>(s.at(at + i))) << (8 * i);
  return v;
}
void set_le(std::string& s, std::size_t at, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) s.at(at + i) = static_cast<char>((v >> (8 * i)) & 0xFF);
}
void append_le(std::string& s, std::uint64_t v, int n) {
  s.append(static_cast<std::size_t>(n), '\0');
  set_le(s, s.size() - n, v, n);
}

}  // namespace

std::string first_difference(const SkeletalGraph& a, const SkeletalGraph& b) {
  if (!same(a.f_min, b.f_min) || !same(a.f_max, b.f_max)) return "f range";
  if (a.refinement_rounds != b.refinement_rounds) return "refinement_rounds";
  if (a.warnings != b.warnings) return "warnings";
  if (a.levels.size() != b.levels.size()) return "level count";
  for (std::size_t i = 0; i < a.levels.size(); ++i)
    if (!same(a.levels[i], b.levels[i])) return "level " + std::to_string(i);
  if (a.arcs.size() != b.arcs.size()) return "arc count";
  for (std::size_t i = 0; i < a.arcs.size(); ++i) {
    const auto &x = a.arcs[i], &y = b.arcs[i];
    if (x.level != y.level || x.lower != y.lower || x.upper != y.upper || !same(x.length, y.length) ||
        !same(x.barycenter, y.barycenter) || !same(x.polyline, y.polyline))
      return "arc " + std::to_string(i);
  }
  if (a.nodes.size() != b.nodes.size()) return "node count";
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    const auto &x = a.nodes[i], &y = b.nodes[i];
    if (x.interval != y.interval || !same(x.area, y.area) || !same(x.barycenter, y.barycenter) ||
        !same(x.f_mean, y.f_mean) || !same(x.f_min, y.f_min) || !same(x.f_max, y.f_max) ||
        x.mesh_vertices != y.mesh_vertices || !same(x.vertices, y.vertices) || x.boundary != y.boundary ||
        x.euler_characteristic != y.euler_characteristic || x.genus != y.genus)
      return "node " + std::to_string(i);
  }
  return "";
}

std::string structural_problem(const SkeletalGraph& g, std::size_t mesh_vertex_count) {
  if (!std::isfinite(g.f_min) || !std::isfinite(g.f_max) || g.f_min > g.f_max) return "f range";
  for (std::size_t i = 0; i < g.levels.size(); ++i)
    if (!std::isfinite(g.levels[i]) || (i > 0 && !(g.levels[i - 1] < g.levels[i]))) return "level " + std::to_string(i);
  for (std::size_t i = 0; i < g.arcs.size(); ++i) {
    const auto& arc = g.arcs[i];
    if (arc.level >= g.levels.size() || arc.lower >= g.nodes.size() || arc.upper >= g.nodes.size() ||
        arc.lower == arc.upper || !std::isfinite(arc.length) || !finite(arc.barycenter))
      return "arc " + std::to_string(i);
    for (const auto& p : arc.polyline)
      if (!finite(p)) return "arc " + std::to_string(i) + " polyline";
  }
  std::vector<int> in_lower(g.arcs.size()), in_upper(g.arcs.size());
  std::vector<char> owned(mesh_vertex_count, 0);
  for (std::size_t n = 0; n < g.nodes.size(); ++n) {
    const auto& r = g.nodes[n];
    if (r.interval > g.levels.size() || !std::isfinite(r.area) || !finite(r.barycenter) || !std::isfinite(r.f_mean) ||
        !std::isfinite(r.f_min) || !std::isfinite(r.f_max))
      return "node " + std::to_string(n);
    for (const auto& p : r.vertices)
      if (!finite(p)) return "node " + std::to_string(n) + " vertex";
    for (auto v : r.mesh_vertices) {
      if (v >= mesh_vertex_count || owned[v]) return "node " + std::to_string(n) + " mesh vertex";
      owned[v] = 1;
    }
    for (auto a : r.boundary) {
      if (a >= g.arcs.size()) return "node " + std::to_string(n) + " boundary";
      if (g.arcs[a].lower == n)
        ++in_lower[a];
      else if (g.arcs[a].upper == n)
        ++in_upper[a];
      else
        return "node " + std::to_string(n) + " lists a foreign arc";
    }
  }
  for (std::size_t i = 0; i < g.arcs.size(); ++i)
    if (in_lower[i] != 1 || in_upper[i] != 1) return "arc " + std::to_string(i) + " boundary count";
  return "";
}

bool is_compressed(const std::string& encoded) { return (get_le(encoded, 6, 2) & 1) != 0; }

std::string payload_of(const std::string& encoded) {
  const std::uint64_t size = get_le(encoded, 8, 8), stored = get_le(encoded, 16, 8);
  const std::string body = encoded.substr(24, static_cast<std::size_t>(stored));
  if (!is_compressed(encoded)) return body;
  std::string out(static_cast<std::size_t>(size), '\0');
  uLongf length = static_cast<uLongf>(size);
  if (uncompress(reinterpret_cast<Bytef*>(&out[0]), &length, reinterpret_cast<const Bytef*>(body.data()),
                 static_cast<uLong>(body.size())) != Z_OK ||
      length != size)
    throw std::runtime_error("test: payload does not inflate");
  return out;
}

std::size_t deflated_size(const std::string& bytes) {
  uLongf length = compressBound(static_cast<uLong>(bytes.size()));
  std::string out(length, '\0');
  if (compress2(reinterpret_cast<Bytef*>(&out[0]), &length, reinterpret_cast<const Bytef*>(bytes.data()),
                static_cast<uLong>(bytes.size()), 1) != Z_OK)
    throw std::runtime_error("test: compress2 failed");
  return length;
}

std::string seal(const std::string& payload, bool compress) {
  std::string stored = payload;
  if (compress) {
    uLongf length = compressBound(static_cast<uLong>(payload.size()));
    stored.assign(length, '\0');
    if (compress2(reinterpret_cast<Bytef*>(&stored[0]), &length, reinterpret_cast<const Bytef*>(payload.data()),
                  static_cast<uLong>(payload.size()), 6) != Z_OK)
      throw std::runtime_error("test: compress2 failed");
    stored.resize(length);
  }
  std::string out = "SFXG";
  append_le(out, 1, 2);
  append_le(out, compress ? 1 : 0, 2);
  append_le(out, payload.size(), 8);
  append_le(out, stored.size(), 8);
  out += stored;
  append_le(out, crc32(0L, reinterpret_cast<const Bytef*>(out.data()), static_cast<uInt>(out.size())), 4);
  return out;
}

std::vector<std::pair<std::string, std::vector<double>>> all_measures(const TriangleMesh& mesh, const ScalarField& f,
                                                                      const SkeletalGraph& graph,
                                                                      const MeshContext* context) {
  static PluginRegistry* registry = [] {
    auto* r = new PluginRegistry;  // lives for the process, like the plugins it holds
    r->add_static(&sfx::testing::register_builtin_plugins);
    return r;
  }();
  std::vector<std::pair<std::string, std::vector<double>>> out;
  const SizeGraphInput input{mesh, f, graph, context};
  for (const auto& name : registry->names(PluginKind::measuring)) {
    const auto& plugin = registry->get(PluginKind::measuring, name);
    const auto phi = make_measuring(plugin, default_params(plugin.descriptor.params));
    out.emplace_back(name, phi->evaluate(input));
  }
  return out;
}

std::uint32_t get_u32(const std::string& s, std::size_t at) { return static_cast<std::uint32_t>(get_le(s, at, 4)); }
void set_u32(std::string& s, std::size_t at, std::uint32_t v) { set_le(s, at, v, 4); }
void set_u64(std::string& s, std::size_t at, std::uint64_t v) { set_le(s, at, v, 8); }
void set_f64(std::string& s, std::size_t at, double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, sizeof v);
  set_le(s, at, v, 8);
}

}  // namespace sfx_codec_test
