// Mapping function `integral-geodesic` (paper §4.2, f3): Hilaga et al.'s normalized integral
// geodesic distance. The algorithm is sfx::integral_geodesic_distance (the framework's
// sfx/geodesic/geodesic.hpp); the geodesic solver it shares with curvature-geodesic comes through the SDK
// (sfx/geodesic_solver.hpp).
#include <sfx/geodesic/geodesic.hpp>
#include <sfx/geodesic_solver.hpp>
#include <sfx/plugin.hpp>

namespace {

using namespace sfx;

class IntegralGeodesic final : public MappingFunction {
 public:
  explicit IntegralGeodesic(const Params& p)
      : samples_(static_cast<std::size_t>(p.get_int("samples"))),
        method_(parse_geodesic_method(p.get_string("geodesic"))) {}
  ScalarField evaluate(const TriangleMesh& mesh) const override {
    return integral_geodesic_distance(mesh, samples_, method_);
  }
  // The solver (for heat: two sparse factorizations) is shared with curvature-geodesic.
  ScalarField evaluate_in(const TriangleMesh& mesh, const MeshContext& context) const override {
    return integral_geodesic_distance(*shared_geodesic_solver(context, mesh, method_), samples_);
  }

 private:
  std::size_t samples_;
  GeodesicMethod method_;
};

}  // namespace

// 1.1.0: ties kept in the intrinsic triangulation; a spread below 2% is constant.
SFX_PLUGIN_LIBRARY(integral_geodesic, "1.1.0") {
  registrar.add(sfx::make_mapping_plugin<IntegralGeodesic>(
      {"integral-geodesic",
       library_version,
       "normalized integral geodesic distance of Hilaga et al. (paper 4.2, f3)",
       "f3(v) = sum_i g(v, b_i) * area(b_i), normalized to [0, 1] as (f - min) / (max - min), or 0 everywhere "
       "when max - min is below 2% of max (the estimate's own variation on a sphere is 0.6%). "
       "g is the geodesic distance on the surface; {b_i} is an almost uniform sample of `samples` "
       "vertices chosen by farthest-point sampling (b_0 = the vertex farthest from the surface "
       "barycenter, so the result does not depend on vertex order or pose; each next sample is the "
       "vertex geodesically farthest from those chosen); area(b_i) is the area of b_i's geodesic "
       "Voronoi cell (barycentric areas of the vertices nearest to b_i). f3 is small near the "
       "geodesic centre of the surface and maximal at the tips of protrusions. Invariances: "
       "geodesic distances are intrinsic, so f3 is invariant under rotations, reflections and "
       "translations and, thanks to the normalization, under uniform scaling; it is also nearly "
       "invariant under isometric bending (pose changes of articulated shapes).",
       {ParamSpec::integer("samples", 48, 1, 4096,
                           "number of farthest-point samples b_i; the cost is one geodesic solve per sample"),
        ParamSpec::choice("geodesic", "heat", geodesic_method_names(),
                          "geodesic distance: heat (heat method on an intrinsic Delaunay "
                          "triangulation; fast), exact (CGAL exact polyhedral shortest paths; slow) "
                          "or dijkstra (shortest paths along edges, as in Hilaga et al.)")}}));
}
