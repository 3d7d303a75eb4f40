// G^f: level placement, validation, topological refinement (§4.1) and multiresolution.
#include <sfx/graph/skeleton.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>

#include <sfx/error.hpp>

#include "graph/level_partition.hpp"

namespace sfx {
namespace {

constexpr int kMaxLevels = 1 << 20;
constexpr int kMaxRefinementRounds = 64;

std::string mesh_label(const TriangleMesh& mesh) {
  return mesh.source.empty() ? std::string("mesh") : "mesh '" + mesh.source + "'";
}

void check_field(const TriangleMesh& mesh, const ScalarField& f) {
  if (f.size() != mesh.vertex_count()) {
    std::ostringstream msg;
    msg << "skeletal graph of " << mesh_label(mesh) << ": the mapping function has " << f.size()
        << " values but the mesh has " << mesh.vertex_count() << " vertices; it must give exactly one value per vertex";
    throw Error(msg.str());
  }
  for (std::size_t v = 0; v < f.size(); ++v) {
    if (!std::isfinite(f[v])) {
      std::ostringstream msg;
      msg << "skeletal graph of " << mesh_label(mesh) << ": the mapping function is " << f[v] << " at vertex " << v
          << "; it must be finite at every vertex";
      throw Error(msg.str());
    }
  }
}

void check_settings(const SkeletonSettings& s) {
  if (s.levels < 0 || s.levels > kMaxLevels) {
    std::ostringstream msg;
    msg << "skeletal graph: levels = " << s.levels << " is out of range; expected 0 .. " << kMaxLevels;
    throw ConfigError(msg.str());
  }
  if (s.max_refinement_rounds < 0 || s.max_refinement_rounds > kMaxRefinementRounds) {
    std::ostringstream msg;
    msg << "skeletal graph: max_refinement_rounds = " << s.max_refinement_rounds << " is out of range; expected 0 .. "
        << kMaxRefinementRounds;
    throw ConfigError(msg.str());
  }
  if (s.explicit_levels.size() > std::size_t(kMaxLevels)) {
    std::ostringstream msg;
    msg << "skeletal graph: " << s.explicit_levels.size() << " explicit levels; at most " << kMaxLevels;
    throw ConfigError(msg.str());
  }
}

void check_explicit_levels(const std::vector<double>& levels, double f_min, double f_max) {
  for (std::size_t i = 0; i < levels.size(); ++i) {
    std::ostringstream msg;
    msg << "skeletal graph: explicit level " << i << " (" << levels[i] << ") ";
    if (!std::isfinite(levels[i])) {
      msg << "is not finite";
      throw ConfigError(msg.str());
    }
    if (!(levels[i] > f_min && levels[i] < f_max)) {
      msg.precision(17);
      msg << "is not strictly inside the range (" << f_min << ", " << f_max
          << ") of the mapping function; explicit levels are values of f itself (not fractions of its range), "
             "so they must lie strictly between its minimum and maximum on every mesh (f1's range differs from "
             "mesh to mesh); give a count (levels: 15) for levels spread uniformly over each mesh's range";
      throw ConfigError(msg.str());
    }
    if (i > 0 && !(levels[i] > levels[i - 1])) {
      msg << "is not greater than level " << i - 1 << " (" << levels[i - 1]
          << "); explicit levels must be strictly increasing";
      throw ConfigError(msg.str());
    }
  }
}

bool is_degenerate(double f_min, double f_max) {
  return f_max - f_min <= 1e-12 * std::max({1.0, std::abs(f_min), std::abs(f_max)});
}

std::string interval_text(const SkeletalGraph& g, std::size_t k) {
  std::ostringstream out;
  out << "interval " << k << " (f in (" << (k == 0 ? g.f_min : g.levels[k - 1]) << ", "
      << (k == g.levels.size() ? g.f_max : g.levels[k]) << "))";
  return out.str();
}

// Levels that split regions with a handle: the midpoint of the range of f over the region's own
// vertices (the handle's saddles are among them), which lies strictly inside the interval.
std::vector<double> splitting_levels(const SkeletalGraph& g, const std::vector<double>& f) {
  std::vector<double> extra;
  for (const auto& region : g.nodes) {
    if (region.genus <= 0 || region.mesh_vertices.empty()) continue;
    double lo = f[region.mesh_vertices.front()], hi = lo;
    for (auto v : region.mesh_vertices) lo = std::min(lo, f[v]), hi = std::max(hi, f[v]);
    const double c = lo + 0.5 * (hi - lo);
    const double below = region.interval == 0 ? g.f_min : g.levels[region.interval - 1];
    const double above = region.interval == g.levels.size() ? g.f_max : g.levels[region.interval];
    if (c > lo && c < hi && c > below && c < above) extra.push_back(c);
  }
  std::sort(extra.begin(), extra.end());
  extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
  return extra;
}

SkeletalGraph build_refined(const TriangleMesh& mesh, const detail::MeshEdges& edges, const std::vector<double>& f,
                            double f_min, double f_max, std::vector<double> levels, bool refine, int max_rounds) {
  auto graph = detail::partition_by_levels(mesh, edges, f, f_min, f_max, levels);
  int rounds = 0;
  auto handles = [&] {
    return std::any_of(graph.nodes.begin(), graph.nodes.end(), [](const Region& r) { return r.genus > 0; });
  };
  bool stuck = false;
  while (refine && handles() && rounds < max_rounds) {
    const auto extra = splitting_levels(graph, f);
    if (extra.empty()) {
      stuck = true;
      break;
    }
    std::vector<double> merged;
    merged.reserve(levels.size() + extra.size());
    std::merge(levels.begin(), levels.end(), extra.begin(), extra.end(), std::back_inserter(merged));
    levels = std::move(merged);
    ++rounds;
    graph = detail::partition_by_levels(mesh, edges, f, f_min, f_max, levels);
  }
  graph.refinement_rounds = rounds;
  if (handles()) {
    int missing = 0;
    std::ostringstream msg;
    msg << "skeletal graph of " << mesh_label(mesh) << ": ";
    std::ostringstream where;
    for (const auto& region : graph.nodes) {
      if (region.genus <= 0) continue;
      missing += region.genus;
      where << (missing == region.genus ? "" : "; ") << "the region in " << interval_text(graph, region.interval)
            << " has genus " << region.genus;
    }
    if (!refine) {
      msg << "refinement is off and " << where.str();
    } else if (stuck) {
      msg << "after " << rounds << " refinement round(s) " << where.str()
          << ", and no level can separate its saddles (equal values of f)";
    } else {
      msg << "after " << rounds << " refinement rounds (the bound) " << where.str() << "; raise max_refinement_rounds";
    }
    msg << ". The graph has " << missing << " cycle(s) fewer than the surface has handles.";
    graph.warnings.push_back(msg.str());
  }
  return graph;
}

struct Prepared {
  detail::MeshEdges edges;
  double f_min = 0, f_max = 0;
};

Prepared prepare(const TriangleMesh& mesh, const ScalarField& f) {
  check_field(mesh, f);
  Prepared p;
  p.edges = detail::build_mesh_edges(mesh);
  const auto [lo, hi] = std::minmax_element(f.values.begin(), f.values.end());
  p.f_min = *lo;
  p.f_max = *hi;
  return p;
}

SkeletalGraph degenerate_graph(const TriangleMesh& mesh, const ScalarField& f, const Prepared& p) {
  auto graph = detail::partition_by_levels(mesh, p.edges, f.values, p.f_min, p.f_max, {});
  std::ostringstream msg;
  msg.precision(17);
  msg << "skeletal graph of " << mesh_label(mesh) << ": the mapping function is constant (range [" << p.f_min << ", "
      << p.f_max << "]); no level can be placed, the graph has a single node";
  graph.warnings.push_back(msg.str());
  return graph;
}

}  // namespace

std::vector<double> uniform_levels(double f_min, double f_max, int count) {
  if (count < 0 || count > kMaxLevels) {
    std::ostringstream msg;
    msg << "uniform_levels: count = " << count << " is out of range; expected 0 .. " << kMaxLevels;
    throw ConfigError(msg.str());
  }
  std::vector<double> levels;
  levels.reserve(std::size_t(count));
  const double step = (f_max - f_min) / (double(count) + 1);
  for (int i = 1; i <= count; ++i) {
    const double level = f_min + i * step;
    // Rounding can only matter for absurdly narrow ranges; keep the levels strictly inside.
    if (level > f_min && level < f_max && (levels.empty() || level > levels.back())) levels.push_back(level);
  }
  return levels;
}

SkeletalGraph build_skeletal_graph(const TriangleMesh& mesh, const ScalarField& f, const SkeletonSettings& settings) {
  check_settings(settings);
  const auto p = prepare(mesh, f);
  if (is_degenerate(p.f_min, p.f_max)) return degenerate_graph(mesh, f, p);
  std::vector<double> levels;
  if (!settings.explicit_levels.empty()) {
    check_explicit_levels(settings.explicit_levels, p.f_min, p.f_max);
    levels = settings.explicit_levels;
  } else {
    levels = uniform_levels(p.f_min, p.f_max, settings.levels);
  }
  return build_refined(mesh, p.edges, f.values, p.f_min, p.f_max, std::move(levels), settings.refine,
                       settings.max_refinement_rounds);
}

std::vector<SkeletalGraph> build_multiresolution(const TriangleMesh& mesh, const ScalarField& f, int base_levels,
                                                 int resolutions) {
  if (base_levels < 0 || resolutions < 1) {
    std::ostringstream msg;
    msg << "skeletal graph multiresolution: base_levels = " << base_levels << " and resolutions = " << resolutions
        << "; expected base_levels >= 0 and resolutions >= 1";
    throw ConfigError(msg.str());
  }
  const auto p = prepare(mesh, f);
  std::vector<SkeletalGraph> graphs;
  long long count = base_levels;
  std::vector<double> previous;
  for (int r = 0; r < resolutions; ++r) {
    if (count > kMaxLevels) {
      std::ostringstream msg;
      msg << "skeletal graph multiresolution: resolution " << r << " would need " << count << " levels (at most "
          << kMaxLevels << "); use fewer resolutions";
      throw ConfigError(msg.str());
    }
    if (is_degenerate(p.f_min, p.f_max)) {
      graphs.push_back(degenerate_graph(mesh, f, p));
    } else {
      const auto uniform = uniform_levels(p.f_min, p.f_max, int(count));
      std::vector<double> levels;
      std::set_union(uniform.begin(), uniform.end(), previous.begin(), previous.end(), std::back_inserter(levels));
      levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
      graphs.push_back(build_refined(mesh, p.edges, f.values, p.f_min, p.f_max, std::move(levels), true,
                                     SkeletonSettings{}.max_refinement_rounds));
      previous = graphs.back().levels;
    }
    count = 2 * count + 1;
  }
  return graphs;
}

std::vector<NodeId> face_regions(const TriangleMesh& mesh, const ScalarField& f, const SkeletalGraph& graph) {
  const auto p = prepare(mesh, f);
  detail::PieceIndex index;
  const auto check = detail::partition_by_levels(mesh, p.edges, f.values, p.f_min, p.f_max, graph.levels, &index);
  if (check.node_count() != graph.node_count() || check.arc_count() != graph.arc_count()) {
    std::ostringstream msg;
    msg << "face_regions: the skeletal graph (" << graph.node_count() << " nodes, " << graph.arc_count()
        << " arcs) was not built from " << mesh_label(mesh) << " and this field (which give " << check.node_count()
        << " nodes, " << check.arc_count() << " arcs at its levels)";
    throw Error(msg.str());
  }
  std::vector<NodeId> result(mesh.face_count());
  for (std::size_t t = 0; t < mesh.face_count(); ++t) {
    const auto& tri = mesh.triangles[t];
    const double centroid = (f[tri[0]] + f[tri[1]] + f[tri[2]]) / 3.0;
    auto k = std::uint32_t(std::upper_bound(graph.levels.begin(), graph.levels.end(), centroid) - graph.levels.begin());
    const auto lo = index.face_first[t];
    const auto hi = lo + (index.piece_offset[t + 1] - index.piece_offset[t]) - 1;
    k = std::clamp(k, lo, hi);
    result[t] = index.node(FaceId(t), k);
  }
  return result;
}

}  // namespace sfx
