// Building the skeletal graph G^f of paper §4.1 from a closed triangle mesh and a vertex field f:
// nodes are the connected regions between consecutive level sets, arcs the contours.
#pragma once

#include <string>
#include <vector>

#include <sfx/mesh.hpp>
#include <sfx/scalar_field.hpp>
#include <sfx/skeletal_graph.hpp>

namespace sfx {

struct SkeletonSettings {
  int levels = 15;                      // nv: uniform levels strictly inside (f_min, f_max)
  std::vector<double> explicit_levels;  // if non-empty, used instead of `levels`
  bool refine = true;                   // insert levels until no region has a handle (§4.1)
  int max_refinement_rounds = 16;
};

// The level values f_i = f_min + i (f_max - f_min) / (count + 1), i = 1..count.
std::vector<double> uniform_levels(double f_min, double f_max, int count);

// G^f of `mesh` (closed, oriented 2-manifold; each edge in exactly two faces) under f.
// A vertex with f(v) equal to a level counts as lying above it (symbolic perturbation), so every
// field is handled exactly. A constant field gives one node and a warning. With `refine`, regions
// with genus > 0 get extra levels (bisection of their range of f) until the graph has as many
// independent cycles as the surface has handles, or the round bound is hit; a region left with a
// handle (also with refine off) is named in graph.warnings.
// Throws sfx::Error for a field of the wrong size or with non-finite values, sfx::ConfigError for
// invalid settings, sfx::MeshError for a mesh that is not a closed oriented 2-manifold.
SkeletalGraph build_skeletal_graph(const TriangleMesh& mesh, const ScalarField& f,
                                   const SkeletonSettings& settings = {});

// G^f at `resolutions` nested resolutions: base_levels, 2 base_levels + 1, 4 base_levels + 3, ...
// uniform levels (each resolution halves every interval of the previous one); each resolution also
// keeps every level the previous one had, including refinement levels, so the level sets nest.
std::vector<SkeletalGraph> build_multiresolution(const TriangleMesh& mesh, const ScalarField& f, int base_levels,
                                                 int resolutions);

// For each face, the node containing the piece of the face where f takes its centroid value
// (the mean of its three vertex values). `graph` must have been built from this mesh and field.
std::vector<NodeId> face_regions(const TriangleMesh& mesh, const ScalarField& f, const SkeletalGraph& graph);

// OBJ for viewers: one vertex per node at its barycenter and one `l` line per arc (object
// "skeleton"); with `contours`, each arc's polyline as a closed `l` line (object "contours").
// Written atomically (path + ".tmp", then renamed). Throws sfx::Error if the file cannot be written.
void write_skeleton_obj(const SkeletalGraph& graph, const std::string& path, bool contours = true);

// ASCII PLY of the mesh with each face coloured by its region (face_regions), distinct colours per
// node. Written atomically.
void write_region_ply(const TriangleMesh& mesh, const ScalarField& f, const SkeletalGraph& graph,
                      const std::string& path);

}  // namespace sfx
