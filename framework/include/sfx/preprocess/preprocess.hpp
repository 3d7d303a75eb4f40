// The preprocessing stage: an ordered list of named, parameterized repair steps between reading a
// file and build_mesh's strict validation, so that broken real-world inputs (polygon soups, holes,
// several shells, flipped faces, point clouds) enter the same pipeline. Each step records what it
// changed per model (StepReport), which the experiment writes to results.json.
//
// Steps (stable order, see preprocess_steps() for every parameter's doc, bounds and default):
//   from-points  oriented point cloud -> closed surface (CGAL Poisson reconstruction)
//   orient       soup -> consistently oriented manifold soup: near-coincident vertices merged,
//                degenerate and duplicate faces removed, CGAL orient_polygon_soup
//   stitch       merges boundary edges that coincide (CGAL stitch_borders)
//   fill-holes   triangulates, refines and fairs each boundary loop up to a size limit
//   components   several connected components: keep the largest, refuse, or merge them into one
//                solid (merge-by-hull: inner shells dropped, intersecting ones united, disjoint
//                ones bridged by convex hulls)
//   remesh       isotropic remeshing to a target edge length or face count (CGAL PMP)
//   simplify     quadric edge collapse to a vertex fraction or face budget (OpenMesh decimater)
// "from-soup" is an alias of "orient".
#pragma once

#include <map>
#include <sfx/mesh/mesh_io.hpp>  // PolygonSoup, TriangleMesh, MeshLoadOptions
#include <sfx/params.hpp>        // ParamSpec, Params
#include <string>
#include <vector>

namespace sfx {

struct PreprocessStep {
  std::string name;
  Params params;  // complete (defaults filled from the step's schema)
};

struct PreprocessStepInfo {
  std::string name;
  std::string doc;
  std::vector<ParamSpec> schema;
};

// Every step sfx knows, in a stable order.
const std::vector<PreprocessStepInfo>& preprocess_steps();
// nullptr if unknown; "from-soup" resolves to "orient".
const PreprocessStepInfo* find_preprocess_step(const std::string& name);

// What one step did to one model: counters such as holes_filled, holes_left, faces_reoriented,
// vertices_merged, components_dropped, faces_before, faces_after, seconds; notes in words
// (e.g. "hole of 412 edges above max_hole_edges=200 left open").
struct StepReport {
  std::string step;
  std::map<std::string, double> changes;
  std::vector<std::string> notes;
};

struct PreprocessReport {
  std::vector<StepReport> steps;
};

// Applies the steps in order to the soup (a point cloud is a soup with no faces and soup.normals
// set) and returns the result as a soup ready for build_mesh. Throws MeshError naming soup.source
// and the step on failure (unknown step name, a point cloud given to a mesh step, ...).
PolygonSoup preprocess(PolygonSoup soup, const std::vector<PreprocessStep>& steps, PreprocessReport* report = nullptr);

// read (mesh or, if the first step is from-points, point cloud) -> preprocess -> build_mesh. When
// build_mesh's validation fails, the MeshError message names for each problem the step that could
// fix it (boundary-edges -> fill-holes or stitch; components -> components; inconsistent
// orientation / non-manifold / degenerate / unreferenced -> orient) unless that step already ran.
TriangleMesh load_preprocessed(const std::string& path, const std::vector<PreprocessStep>& steps,
                               const MeshLoadOptions& options = {}, PreprocessReport* report = nullptr);
TriangleMesh build_preprocessed(PolygonSoup soup, const std::vector<PreprocessStep>& steps,
                                const MeshLoadOptions& options = {}, PreprocessReport* report = nullptr);

// Point clouds: .xyz/.pwn (x y z nx ny nz per line; '#' comments and blank lines allowed) and
// PLY with vertex normals (nx ny nz) and no faces. Errors name the file and the line.
PolygonSoup read_point_cloud(const std::string& path);

}  // namespace sfx
