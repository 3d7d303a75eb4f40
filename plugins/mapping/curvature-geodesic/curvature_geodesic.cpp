// Mapping function `curvature-geodesic` (paper §4.2, f4): minus the geodesic distance from the
// nearest protrusion tip. The algorithm is sfx::curvature_geodesic_distance (the framework's
// sfx/geodesic/features.hpp); the geodesic solver it shares with integral-geodesic comes through the SDK
// (sfx/geodesic_solver.hpp).
#include <sfx/geodesic/features.hpp>
#include <sfx/geodesic_solver.hpp>
#include <sfx/plugin.hpp>

namespace {

using namespace sfx;

class CurvatureGeodesic final : public MappingFunction {
 public:
  explicit CurvatureGeodesic(const Params& p)
      : scale_(p.get_real("scale")),
        threshold_(p.get_real("threshold")),
        method_(parse_geodesic_method(p.get_string("geodesic"))) {}
  ScalarField evaluate(const TriangleMesh& mesh) const override {
    return curvature_geodesic_distance(mesh, scale_, threshold_, method_);
  }
  // The solver (for heat: two sparse factorizations) is shared with integral-geodesic.
  ScalarField evaluate_in(const TriangleMesh& mesh, const MeshContext& context) const override {
    return curvature_geodesic_distance(*shared_geodesic_solver(context, mesh, method_), scale_, threshold_);
  }

 private:
  double scale_, threshold_;
  GeodesicMethod method_;
};

}  // namespace

// 1.1.0: ties kept in the intrinsic triangulation.
SFX_PLUGIN_LIBRARY(curvature_geodesic, "1.1.0") {
  registrar.add(sfx::make_mapping_plugin<CurvatureGeodesic>(
      {"curvature-geodesic",
       library_version,
       "minus the geodesic distance from the nearest protrusion tip (paper 4.2, f4)",
       "f4(v) = -min_i g(v, p_i), g the geodesic distance, {p_i} the tips of the protrusions at "
       "scale r = `scale` (the mesh is normalized into the unit sphere, so r is a fraction of the "
       "bounding radius). Cap-likeness of the surface around a point p: the piece of surface inside "
       "the ball B(p, r) connected to p has area A; cap(p) = 1 - A / (pi r^2) if that piece is a "
       "topological disk bending away from its outward normal (convex), else 0. Flat and blob-like "
       "parts give cap ~ 0 (a sphere exactly 0), the tip of a thin protrusion of radius rho gives "
       "~ 1 - 2 rho / r, a cone of half-angle a gives 1 - sin a; along a tube the ball cuts an "
       "annulus, so cap = 0. Feature points: cap is evaluated at a Poisson-disk set of centres "
       "(spacing r/6, chosen in order of decreasing distance from the barycenter); each connected "
       "cluster of centres with cap >= `threshold` (adjacent = their nearest-vertex cells touch) "
       "gives one tip, the strongest vertex around its strongest centre (larger cap; ties: farther "
       "from the barycenter, then lower index); tips closer than r to a stronger one are dropped. "
       "Fallback: if no centre reaches the threshold, the strongest centre's best vertex is the one "
       "feature point, so there is always at least one. All distances come from one multi-source "
       "solve; f4 is 0 at the tips and negative elsewhere. Invariances: cap and g depend only on "
       "distances and areas, so f4 is invariant under rotations, reflections and translations, and "
       "under uniform scaling because the mesh is normalized first; it is nearly invariant under "
       "isometric bending (pose). Needs outward-oriented triangles (the framework guarantees it).",
       {ParamSpec::real("scale", 0.3, 0.01, 2.0,
                        "neighbourhood radius r at which cap-likeness is measured (unit: bounding-sphere radius)"),
        ParamSpec::real("threshold", 0.3, 0.01, 1.0, "minimum cap-likeness (1 - area / (pi r^2)) of a protrusion tip"),
        ParamSpec::choice("geodesic", "heat", geodesic_method_names(),
                          "geodesic distance: heat (heat method, intrinsic Delaunay), exact "
                          "(CGAL exact shortest paths; slow) or dijkstra (along edges, as in the paper)")}}));
}
