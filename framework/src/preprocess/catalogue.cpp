// The catalogues of preprocess and degrade steps: names, docs and parameter schemas. Kept apart
// from the step implementations (CGAL, OpenMesh) so that the experiment loader's fuzzer links
// the real schemas without any geometry.
#include <cmath>
#include <sfx/preprocess/degrade.hpp>
#include <sfx/preprocess/preprocess.hpp>

namespace sfx {
namespace {

using Spec = ParamSpec;

std::vector<PreprocessStepInfo> make_preprocess_steps() {
  std::vector<PreprocessStepInfo> steps;
  steps.push_back(
      {"from-points",
       "oriented point cloud (x y z nx ny nz) -> closed surface by CGAL's Poisson surface reconstruction; the "
       "largest connected component of the result is kept",
       {Spec::integer("spacing_neighbors", 6, 1, 100,
                      "neighbours used for the average point spacing, the unit of radius and distance"),
        Spec::real("angle", 20.0, 1.0, 30.0, "surface mesher: minimum triangle angle, degrees"),
        Spec::real("radius", 30.0, 0.1, 1000.0, "surface mesher: maximum triangle size, in average spacings"),
        Spec::real("distance", 0.375, 0.01, 10.0,
                   "surface mesher: maximum distance to the implicit surface, in average spacings"),
        Spec::boolean("keep_largest", true, "keep only the largest connected component of the reconstruction")}});
  steps.push_back(
      {"orient",
       "polygon soup -> consistently oriented manifold soup: merges vertices closer than merge_tolerance, removes "
       "degenerate and duplicate faces and unused vertices, orients with CGAL's orient_polygon_soup (vertices on "
       "non-manifold edges are duplicated) and turns every closed component outward. Alias: from-soup",
       {Spec::real("merge_tolerance", 1e-6, 0.0, 0.1,
                   "vertices closer than this fraction of the bounding-box diagonal are merged; 0 (or below "
                   "1e-15) merges only identical coordinates"),
        Spec::boolean("remove_duplicate_faces", true, "faces over the same vertex set as an earlier face are removed"),
        Spec::boolean("outward", true, "flip every component whose enclosed signed volume is negative")}});
  steps.push_back({"stitch",
                   "merges boundary edges whose end points coincide (CGAL stitch_borders), e.g. seams of separately "
                   "modelled patches",
                   {}});
  steps.push_back(
      {"fill-holes",
       "triangulates, refines and fairs every boundary loop within both limits (CGAL "
       "triangulate_refine_and_fair_hole); larger holes are left open and reported",
       {Spec::integer("max_hole_edges", 1000, 3, 1000000, "holes with more boundary edges are left open"),
        Spec::real("max_hole_diameter", 0.25, 0.0, 10.0,
                   "holes whose loop bounding-box diagonal exceeds this fraction of the mesh's are left open"),
        Spec::boolean("fair", true, "fair the patch (smooth continuation of the surround); off: flat refined patch"),
        Spec::integer("fairing_continuity", 1, 0, 2, "0: C0 (membrane), 1: C1 (tangent), 2: C2 (curvature)"),
        Spec::real("density", std::sqrt(2.0), 0.1, 10.0,
                   "refinement density factor: larger values give more (smaller) patch triangles")}});
  steps.push_back(
      {"components",
       "several connected components (through shared vertices): keep the largest, refuse the model, or merge "
       "them into one solid (merge-by-hull: every component must be closed; shells inside another component are "
       "dropped, components whose surfaces intersect are united by CGAL corefinement, and the remaining ones are "
       "joined along the minimum spanning tree of their closest-vertex gaps by the convex hull of the vertices "
       "near each gap; a hull that spans a loop of the surface changes the genus, which the report says)",
       {Spec::choice("policy", "largest", {"largest", "merge-by-hull", "error"},
                     "largest: drop all but the largest component; merge-by-hull: one solid from all of them; "
                     "error: refuse the model"),
        Spec::choice("by", "area", {"area", "faces"}, "what 'largest' measures"),
        Spec::real("bridge_radius", 0.02, 0.0, 1.0,
                   "merge-by-hull: a bridge takes the vertices of both sides within max(gap, bridge_radius) of "
                   "the gap's end points (at least the 10 nearest per side); fraction of the bounding-box diagonal"),
        Spec::choice("bridge", "hull", {"hull", "tube"},
                     "merge-by-hull: hull = the convex hull of the vertices near the gap, united with both sides "
                     "(falls back to a tube when a side intersects itself, which blocks the union); tube = a thin "
                     "tube between the two nearest triangles (a connected sum: no boolean operation, genus kept)"),
        Spec::real("max_gap", 0.1, 0.0, 10.0,
                   "merge-by-hull: components farther apart than this fraction of the bounding-box diagonal are "
                   "refused (use policy largest)")}});
  steps.push_back(
      {"remesh",
       "isotropic remeshing (CGAL PMP) to a target edge length or face count",
       {Spec::real("target_edge_length", 0.0, 0.0, 1.0,
                   "target edge length as a fraction of the bounding-box diagonal; 0: from target_faces, or the "
                   "current mean edge length"),
        Spec::integer("target_faces", 0, 0, 10000000,  // kMaxRemeshFaces
                      "approximate face count wanted (used when target_edge_length is 0); 0: keep the resolution"),
        Spec::integer("iterations", 3, 1, 50, "remeshing iterations")}});
  steps.push_back(
      {"simplify",
       "quadric edge collapse (OpenMesh decimater, normal flips refused) to a vertex fraction or a face budget; "
       "the paper's robustness test (§7.2) keeps 10% of the vertices",
       {Spec::real("vertex_fraction", 0.1, 0.0, 1.0, "fraction of the vertices kept (used when target_faces is 0)"),
        Spec::integer("target_faces", 0, 0, 100000000, "face budget; 0: use vertex_fraction")}});
  return steps;
}

Spec seed_spec() { return Spec::integer("seed", 1, 0, 9007199254740991.0, "random seed (same seed, same damage)"); }

std::vector<DegradeStepInfo> make_degrade_steps() {
  std::vector<DegradeStepInfo> steps;
  steps.push_back(
      {"punch-holes",
       "removes the faces around `count` random vertices: all faces touching the vertices within a Euclidean "
       "radius that are connected to the centre through such vertices (so a hole never jumps to a nearby sheet); "
       "radii spread evenly over [min_radius, max_radius]; faces are also removed where a vertex would be pinched, "
       "so that every hole is bounded by simple loops. A hole that would cut off a part or cut through a handle "
       "(components or genus change) is drawn again at another centre, up to 20 times, then skipped",
       {Spec::integer("count", 3, 1, 1000, "number of holes"),
        Spec::real("min_radius", 0.01, 0.0, 1.0, "radius of the smallest hole, fraction of the bounding-box diagonal"),
        Spec::real("max_radius", 0.04, 0.0, 1.0, "radius of the largest hole, fraction of the bounding-box diagonal"),
        seed_spec()}});
  steps.push_back(
      {"split-components",
       "adds `count` small closed octahedra far from the mesh (extra shells, as debris in scanned or modelled "
       "files): centred at distance (0.5 + distance) x diagonal from the bounding-box centre along +x, +y, +z, "
       "-x, ... in turn",
       {Spec::integer("count", 1, 1, 100, "number of extra shells"),
        Spec::real("size", 0.05, 1e-6, 1.0, "octahedron radius, fraction of the bounding-box diagonal"),
        Spec::real("distance", 0.5, 0.0, 100.0, "gap to the bounding box, fraction of its diagonal")}});
  steps.push_back({"flip-faces",
                   "reverses the vertex order of round(fraction x faces) faces chosen at random",
                   {Spec::real("fraction", 0.1, 0.0, 1.0, "fraction of the faces flipped"), seed_spec()}});
  steps.push_back(
      {"to-soup",
       "one vertex copy per face corner (no shared vertices), optionally jittered, faces shuffled and some faces "
       "repeated: what STL and many exporters produce",
       {Spec::boolean("shuffle", true, "shuffle the face order"),
        Spec::real("duplicate_fraction", 0.0, 0.0, 1.0, "fraction of the faces written twice"),
        Spec::real("jitter", 0.0, 0.0, 0.01,
                   "each copy moves by up to this fraction of the bounding-box diagonal per coordinate"),
        seed_spec()}});
  steps.push_back({"sample-points",
                   "`count` points sampled uniformly by area on the surface, each with its face's unit normal "
                   "(a point cloud: the result has no faces, so this must be the last step)",
                   {Spec::integer("count", 10000, 10, 100000000, "number of points"), seed_spec()}});
  const PreprocessStepInfo* simplify = find_preprocess_step("simplify");
  steps.push_back({"simplify", simplify->doc, simplify->schema});
  steps.push_back({"noise",
                   "moves every vertex along its (area-weighted) normal by a uniform amount in "
                   "[-amplitude, amplitude] x bounding-box diagonal",
                   {Spec::real("amplitude", 0.001, 0.0, 0.1, "fraction of the bounding-box diagonal"), seed_spec()}});
  return steps;
}

}  // namespace

const std::vector<PreprocessStepInfo>& preprocess_steps() {
  static const std::vector<PreprocessStepInfo> steps = make_preprocess_steps();
  return steps;
}

const PreprocessStepInfo* find_preprocess_step(const std::string& name) {
  const std::string key = name == "from-soup" ? std::string("orient") : name;
  for (const auto& info : preprocess_steps())
    if (info.name == key) return &info;
  return nullptr;
}

const std::vector<DegradeStepInfo>& degrade_steps() {
  static const std::vector<DegradeStepInfo> steps = make_degrade_steps();
  return steps;
}

const DegradeStepInfo* find_degrade_step(const std::string& name) {
  for (const auto& info : degrade_steps())
    if (info.name == name) return &info;
  return nullptr;
}

}  // namespace sfx
