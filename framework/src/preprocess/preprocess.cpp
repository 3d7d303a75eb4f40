// The driver that runs the steps in order with a report
// per step, and the load/build wrappers whose validation errors name the step that could help.
// The step catalogue (names, docs, schemas) is in catalogue.cpp.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sfx/error.hpp>
#include <sfx/preprocess/preprocess.hpp>

#include "preprocess/steps.hpp"

namespace sfx {
namespace {

// Fills parameters the caller left out with the schema's defaults; refuses undeclared ones.
Params complete(const PreprocessStepInfo& info, const Params& given, const std::string& context) {
  Params out = default_params(info.schema);
  for (const auto& [name, value] : given.values()) {
    if (!out.has(name)) {
      std::string known;
      for (const auto& spec : info.schema) known += (known.empty() ? "" : ", ") + spec.name;
      throw ConfigError(context + "unknown parameter '" + name +
                        "' (parameters: " + (known.empty() ? std::string("none") : known) + ")");
    }
    out.set(name, value);
  }
  // The YAML/CLI reader checks these too; direct callers of preprocess() get the same guarantee
  // (an unknown choice would otherwise fall through to some default branch silently).
  for (const ParamSpec& spec : info.schema) {
    const ParamValue& value = out.values().at(spec.name);
    const std::string where = context + "parameter '" + spec.name + "' = " + format_param_value(value);
    if (spec.type == ParamType::real || spec.type == ParamType::integer) {
      const double* real = std::get_if<double>(&value);
      const std::int64_t* integer = std::get_if<std::int64_t>(&value);
      if (!integer && !(real && spec.type == ParamType::real))
        throw ConfigError(where + ": expected " + to_string(spec.type));
      const double v = real ? *real : static_cast<double>(*integer);
      if (!std::isfinite(v) || (spec.min && v < *spec.min) || (spec.max && v > *spec.max))
        throw ConfigError(where + ": outside " + format_param_range(spec));
    } else if (spec.type == ParamType::choice) {
      const std::string* choice = std::get_if<std::string>(&value);
      if (!choice || std::find(spec.choices.begin(), spec.choices.end(), *choice) == spec.choices.end()) {
        std::string known;
        for (const std::string& c : spec.choices) known += (known.empty() ? "" : ", ") + c;
        throw ConfigError(where + ": expected one of " + known);
      }
    }
  }
  return out;
}

bool is_point_cloud(const PolygonSoup& soup) { return soup.faces.empty() && !soup.normals.empty(); }

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// " (<note>; <note>)" of the named step's reports, at most three notes.
std::string notes_of(const PreprocessReport& report, const std::string& step) {
  std::vector<std::string> notes;
  for (const StepReport& r : report.steps)
    if (r.step == step) notes.insert(notes.end(), r.notes.begin(), r.notes.end());
  if (notes.empty()) return {};
  std::string out = " (";
  for (std::size_t i = 0; i < std::min<std::size_t>(notes.size(), 3); ++i) out += (i ? "; " : "") + notes[i];
  if (notes.size() > 3) out += "; " + std::to_string(notes.size() - 3) + " more";
  return out + ")";
}

// For each validation problem a step can fix, what to add (or, when that step ran, what to change).
std::string remedies(const MeshValidation& check, const std::vector<PreprocessStep>& steps,
                     const PreprocessReport& report) {
  auto ran = [&](const std::string& name) {
    return std::any_of(steps.begin(), steps.end(), [&](const PreprocessStep& s) {
      const PreprocessStepInfo* info = find_preprocess_step(s.name);
      return info && info->name == name;
    });
  };
  const bool oriented = ran("orient");
  auto orient_fix = [&](const std::string& what) {
    return oriented ? "`orient` ran: " + what : std::string("add `orient` (first)");
  };
  std::string out;
  for (const MeshProblem& p : check.problems) {
    std::string advice;
    if (p.kind == "boundary-edges")
      advice = ran("fill-holes")
                   ? "`fill-holes` ran but left holes open: raise max_hole_edges / max_hole_diameter, or add "
                     "`stitch` before it" +
                         notes_of(report, "fill-holes")
               : oriented ? "add `fill-holes` (or `stitch` before it when the borders coincide)"
                          : "add `orient` (it merges the coincident vertices of a soup) and `fill-holes` (real "
                            "holes; or `stitch` when the borders coincide)";
    else if (p.kind == "components")
      advice = ran("components") ? "`components` ran before a step that split the surface: move it last"
                                 : "add `components` (policy: largest)";
    else if (p.kind == "inconsistent-orientation")
      advice = orient_fix("the surface is not orientable, or a later step broke the orientation");
    else if (p.kind == "non-manifold-edges" || p.kind == "non-manifold-vertices")
      advice = oriented ? "`orient` ran before a step that created them: move it later"
                        : "add `orient` (first; it cuts non-manifold edges and vertices into borders, then "
                          "`fill-holes` closes them)";
    else if (p.kind == "degenerate-faces" || p.kind == "unreferenced-vertices")
      advice = orient_fix("a later step created them: move it later");
    else if (p.kind == "zero-area-faces")
      advice = ran("remesh") ? "`remesh` ran but zero-area faces remain"
                             : "add `remesh` (isotropic remeshing replaces sliver triangles)";
    if (!advice.empty()) out += "\n  - " + p.kind + ": " + advice;
  }
  if (out.empty()) return out;
  return "\npreprocessing could fix this (steps in an experiment's `preprocess:`, or `--preprocess` of sfx "
         "skeleton and `--step` of sfx preprocess, in the order orient, stitch, fill-holes, components):" +
         out;
}

}  // namespace

PolygonSoup preprocess(PolygonSoup soup, const std::vector<PreprocessStep>& steps, PreprocessReport* report) {
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const PreprocessStep& step = steps[i];
    const std::string context = detail::step_context(soup, step.name);
    const PreprocessStepInfo* info = find_preprocess_step(step.name);
    if (!info) {
      std::string known;
      for (const auto& s : preprocess_steps()) known += (known.empty() ? "" : ", ") + s.name;
      throw MeshError(context + "unknown step (steps: " + known + ", from-soup)");
    }
    const Params params = complete(*info, step.params, context);
    if (info->name == "from-points") {
      if (soup.normals.size() != soup.vertices.size() || soup.vertices.empty())
        throw MeshError(context + "needs a point cloud with one normal per point (" +
                        std::to_string(soup.vertices.size()) + " points, " + std::to_string(soup.normals.size()) +
                        " normals); give it a point cloud with normals (.xyz, .pwn, or .ply with nx ny nz)");
    } else if (is_point_cloud(soup)) {
      throw MeshError(context + "the input is a point cloud (" + std::to_string(soup.vertices.size()) +
                      " points, no faces); put `from-points` before this step");
    }
    StepReport step_report;
    step_report.step = info->name;
    const auto faces_before = static_cast<double>(soup.faces.size());
    const auto vertices_before = static_cast<double>(soup.vertices.size());
    const auto start = std::chrono::steady_clock::now();
    if (info->name == "from-points")
      soup = detail::points_to_surface(std::move(soup), params, step_report);
    else if (info->name == "orient")
      soup = detail::orient_soup(std::move(soup), params, step_report);
    else if (info->name == "stitch")
      soup = detail::stitch_soup(std::move(soup), params, step_report);
    else if (info->name == "fill-holes")
      soup = detail::fill_holes_soup(std::move(soup), params, step_report);
    else if (info->name == "components")
      soup = detail::keep_components_soup(std::move(soup), params, step_report);
    else if (info->name == "remesh")
      soup = detail::remesh_soup(std::move(soup), params, step_report);
    else if (info->name == "simplify")
      soup = detail::simplify_soup(std::move(soup), params, step_report);
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    step_report.changes["faces_before"] = faces_before;
    step_report.changes["faces_after"] = static_cast<double>(soup.faces.size());
    step_report.changes["vertices_before"] = vertices_before;
    step_report.changes["vertices_after"] = static_cast<double>(soup.vertices.size());
    step_report.changes["seconds"] = elapsed.count();
    if (report) report->steps.push_back(std::move(step_report));
  }
  return soup;
}

TriangleMesh build_preprocessed(PolygonSoup soup, const std::vector<PreprocessStep>& steps,
                                const MeshLoadOptions& options, PreprocessReport* report) {
  PreprocessReport local;
  PreprocessReport& used = report ? *report : local;
  soup = preprocess(std::move(soup), steps, &used);
  if (is_point_cloud(soup))
    throw MeshError((soup.source.empty() ? std::string("mesh") : soup.source) + ": a point cloud (" +
                    std::to_string(soup.vertices.size()) +
                    " points, no faces) is not a mesh; add `from-points` as the first preprocess step");
  try {
    return build_mesh(soup, options);
  } catch (const MeshError& e) {
    // Only the validation failures have a remedy; the hint is appended to build_mesh's own message.
    const std::string hint = remedies(validate_mesh(soup, options), steps, used);
    if (hint.empty()) throw;
    throw MeshError(std::string(e.what()) + hint);
  }
}

TriangleMesh load_preprocessed(const std::string& path, const std::vector<PreprocessStep>& steps,
                               const MeshLoadOptions& options, PreprocessReport* report) {
  const bool points_first = !steps.empty() && steps.front().name == "from-points";
  const std::string ext = lower_extension(path);
  if (!points_first && (ext == ".xyz" || ext == ".pwn"))
    throw MeshError(path + ": a point cloud file; add `from-points` as the first preprocess step");
  PolygonSoup soup = points_first ? read_point_cloud(path) : read_polygon_soup(path, options);
  return build_preprocessed(std::move(soup), steps, options, report);
}

namespace detail {

std::string step_context(const PolygonSoup& soup, const std::string& step) {
  return (soup.source.empty() ? std::string("mesh") : soup.source) + ": preprocess step '" + step + "': ";
}

double bbox_diagonal(const std::vector<Vec3>& vertices) {
  if (vertices.empty()) return 0;
  Vec3 lo = vertices.front(), hi = vertices.front();
  for (const Vec3& p : vertices) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  return distance(lo, hi);
}

std::size_t remove_unreferenced_vertices(PolygonSoup& soup) {
  constexpr VertexId kUnused = std::numeric_limits<VertexId>::max();
  std::vector<VertexId> remap(soup.vertices.size(), kUnused);
  for (const auto& f : soup.faces)
    for (VertexId v : f) remap[v] = 0;
  VertexId next = 0;
  for (std::size_t v = 0; v < remap.size(); ++v) {
    if (remap[v] == kUnused) continue;
    remap[v] = next;
    soup.vertices[next] = soup.vertices[v];
    if (v < soup.normals.size()) soup.normals[next] = soup.normals[v];
    if (v < soup.vertex_lines.size()) soup.vertex_lines[next] = soup.vertex_lines[v];
    ++next;
  }
  const std::size_t removed = soup.vertices.size() - next;
  soup.vertices.resize(next);
  if (!soup.normals.empty()) soup.normals.resize(next);
  if (!soup.vertex_lines.empty()) soup.vertex_lines.resize(next);
  for (auto& f : soup.faces)
    for (VertexId& v : f) v = remap[v];
  return removed;
}

void require_mesh_soup(const PolygonSoup& soup, const std::string& context) {
  if (soup.faces.empty())
    throw MeshError(context + "the soup has no faces" +
                    (soup.vertices.empty() ? std::string() : " (a point cloud needs `from-points` first)"));
  for (std::size_t v = 0; v < soup.vertices.size(); ++v) {
    const Vec3& p = soup.vertices[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw MeshError(context + "vertex " + std::to_string(v) +
                      (v < soup.vertex_lines.size() ? " (line " + std::to_string(soup.vertex_lines[v]) + ")" : "") +
                      " has a non-finite coordinate; no step can repair that: fix the file");
  }
  for (std::size_t f = 0; f < soup.faces.size(); ++f)
    for (VertexId v : soup.faces[f])
      if (v >= soup.vertices.size())
        throw MeshError(context + "face " + std::to_string(f) +
                        (f < soup.face_lines.size() ? " (line " + std::to_string(soup.face_lines[f]) + ")" : "") +
                        " uses vertex " + std::to_string(v) + " but there are " + std::to_string(soup.vertices.size()) +
                        " vertices; fix the file");
}

}  // namespace detail
}  // namespace sfx
