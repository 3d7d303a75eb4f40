// Mapping function `barycenter-distance` (paper §4.2, f1): Euclidean distance from the surface's
// area-weighted barycenter.
#include <sfx/geometry/mesh_geometry.hpp>
#include <sfx/plugin.hpp>

namespace {

using namespace sfx;

class BarycenterDistance final : public MappingFunction {
 public:
  explicit BarycenterDistance(const Params&) {}
  ScalarField evaluate(const TriangleMesh& mesh) const override {
    const Vec3 center = surface_barycenter(mesh);
    ScalarField f;
    f.values.reserve(mesh.vertex_count());
    for (const Vec3& p : mesh.vertices) f.values.push_back(distance(p, center));
    return f;
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(barycenter_distance, "1.0.0") {
  registrar.add(sfx::make_mapping_plugin<BarycenterDistance>(
      {"barycenter-distance",
       library_version,
       "Euclidean distance from the surface barycenter (paper 4.2, f1)",
       "f1(v) = |v - P_B|, where P_B is the barycenter of the surface: the centroids of the "
       "triangles weighted by their areas (so it does not depend on how densely the surface is "
       "sampled). Level sets are the intersections of the surface with spheres centred at P_B. "
       "Invariances: P_B moves with the surface under rotations, reflections and translations, so "
       "f1 is invariant under them; the framework normalizes the mesh into the unit sphere first, "
       "so f1 is also invariant under uniform scaling. Not pose invariant (depends on the "
       "embedding of articulated parts).",
       {}}));
}
