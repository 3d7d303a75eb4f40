// `components`: connected components through shared vertices (the definition validate_mesh
// uses). policy largest keeps the component with the largest area (or face count) and drops the
// rest; policy error refuses the model with the component sizes; policy merge-by-hull joins
// closed components into one solid (merge_components.cpp: internal shells dropped, intersecting
// ones united, disjoint ones bridged by convex hulls). largest stays the default: several
// components are usually debris, and any merge changes the shape more than dropping it.
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <sfx/error.hpp>

#include "core/union_find.hpp"
#include "preprocess/steps.hpp"

namespace sfx::detail {
namespace {

double polygon_area(const PolygonSoup& soup, const std::vector<VertexId>& face) {
  Vec3 n{0, 0, 0};
  for (std::size_t i = 0; i < face.size(); ++i)
    n += cross(soup.vertices[face[i]], soup.vertices[face[(i + 1) % face.size()]]);
  return 0.5 * norm(n);
}

}  // namespace

PolygonSoup keep_components_soup(PolygonSoup soup, const Params& params, StepReport& report) {
  const std::string context = step_context(soup, "components");
  require_mesh_soup(soup, context);
  UnionFind parts(soup.vertices.size());
  for (const auto& f : soup.faces)
    for (std::size_t i = 1; i < f.size(); ++i) parts.unite(f[i], f[0]);

  // Component id per root, in order of first appearance (deterministic).
  std::vector<std::size_t> id(soup.vertices.size(), SIZE_MAX);
  std::vector<std::size_t> face_component(soup.faces.size());
  std::vector<double> area, faces;
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    const std::size_t root = parts.find(soup.faces[f][0]);
    if (id[root] == SIZE_MAX) {
      id[root] = area.size();
      area.push_back(0);
      faces.push_back(0);
    }
    face_component[f] = id[root];
    area[id[root]] += polygon_area(soup, soup.faces[f]);
    faces[id[root]] += 1;
  }
  const std::size_t count = area.size();
  report.changes["components_found"] = static_cast<double>(count);
  report.changes["components_dropped"] = 0;
  report.changes["faces_dropped"] = 0;
  if (count <= 1) return soup;

  const std::vector<double>& size = params.get_string("by") == "faces" ? faces : area;
  std::vector<std::size_t> order(count);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return size[a] > size[b]; });
  std::string sizes;
  for (std::size_t i = 0; i < std::min<std::size_t>(count, 5); ++i)
    sizes += (i ? ", " : "") + std::to_string(static_cast<std::size_t>(faces[order[i]])) + " faces (area " +
             format_param_value(area[order[i]]) + ")";
  if (count > 5) sizes += ", ...";
  const std::string policy = params.get_string("policy");
  if (policy == "merge-by-hull") {
    soup = merge_components_soup(std::move(soup), face_component, count, params, report);
    // One solid by construction; a second component here would be a bug, refused not passed on.
    UnionFind after(soup.vertices.size());
    for (const auto& f : soup.faces)
      for (std::size_t i = 1; i < f.size(); ++i) after.unite(f[i], f[0]);
    std::size_t roots = 0;
    for (std::size_t v = 0; v < after.size(); ++v) roots += after.is_root(v);
    if (roots != 1)
      throw MeshError(context + "merge-by-hull left " + std::to_string(roots) +
                      " components; use policy largest and report this model");
    return soup;
  }
  if (policy == "error")
    throw MeshError(context + std::to_string(count) + " connected components (" + sizes +
                    "); policy is error: use policy largest to keep the largest, or split the file");

  const std::size_t keep = order.front();
  std::vector<std::vector<VertexId>> kept;
  std::vector<std::size_t> lines;
  std::size_t faces_dropped = 0;
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    if (face_component[f] != keep) {
      ++faces_dropped;
      continue;
    }
    kept.push_back(std::move(soup.faces[f]));
    if (f < soup.face_lines.size()) lines.push_back(soup.face_lines[f]);
  }
  soup.faces = std::move(kept);
  if (!soup.face_lines.empty()) soup.face_lines = std::move(lines);
  remove_unreferenced_vertices(soup);
  report.changes["components_dropped"] = static_cast<double>(count - 1);
  report.changes["faces_dropped"] = static_cast<double>(faces_dropped);
  report.notes.push_back("kept the largest of " + std::to_string(count) + " components: " + sizes);
  return soup;
}

}  // namespace sfx::detail
