// Internal: one function per preprocessing step, each in its own translation unit (the CGAL ones
// are slow to compile), plus the soup helpers they share. Included only by src/preprocess/.
#pragma once

#include <cstddef>
#include <sfx/mesh/mesh_io.hpp>
#include <sfx/params.hpp>
#include <sfx/preprocess/preprocess.hpp>
#include <string>
#include <vector>

namespace sfx::detail {

// "<source>: preprocess step '<step>': " (the prefix of every message a step throws).
std::string step_context(const PolygonSoup& soup, const std::string& step);

// Diagonal of the axis-aligned bounding box of the vertices (0 for an empty soup).
double bbox_diagonal(const std::vector<Vec3>& vertices);

// Drops vertices no face uses and renumbers the faces; keeps normals/lines aligned. Returns the
// number of vertices removed.
std::size_t remove_unreferenced_vertices(PolygonSoup& soup);

// Throws MeshError (context) for a point cloud, non-finite coordinates or out-of-range indices:
// the preconditions of every mesh step.
void require_mesh_soup(const PolygonSoup& soup, const std::string& context);

// The steps. Each returns the new soup and fills `report.changes` / `report.notes`.
PolygonSoup orient_soup(PolygonSoup soup, const Params& params, StepReport& report);           // orient.cpp
PolygonSoup stitch_soup(PolygonSoup soup, const Params& params, StepReport& report);           // stitch.cpp
PolygonSoup fill_holes_soup(PolygonSoup soup, const Params& params, StepReport& report);       // fill_holes.cpp
PolygonSoup keep_components_soup(PolygonSoup soup, const Params& params, StepReport& report);  // components.cpp
// components' policy merge-by-hull (merge_components.cpp): face f belongs to component
// face_component[f] < count; the result is one closed, outward-oriented component.
PolygonSoup merge_components_soup(PolygonSoup soup, const std::vector<std::size_t>& face_component, std::size_t count,
                                  const Params& params, StepReport& report);
// The most faces remesh will make (also the maximum of its target_faces in catalogue.cpp).
constexpr std::size_t kMaxRemeshFaces = 10000000;
PolygonSoup remesh_soup(PolygonSoup soup, const Params& params, StepReport& report);        // remesh.cpp
PolygonSoup simplify_soup(PolygonSoup soup, const Params& params, StepReport& report);      // simplify.cpp
PolygonSoup points_to_surface(PolygonSoup soup, const Params& params, StepReport& report);  // poisson.cpp

}  // namespace sfx::detail
