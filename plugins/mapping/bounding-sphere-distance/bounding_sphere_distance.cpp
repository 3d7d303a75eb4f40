// Mapping function `bounding-sphere-distance` (paper §4.2, f2): Euclidean distance from the centre
// of the minimal enclosing sphere.
#include <sfx/geometry/bounding.hpp>
#include <sfx/plugin.hpp>

namespace {

using namespace sfx;

class BoundingSphereDistance final : public MappingFunction {
 public:
  explicit BoundingSphereDistance(const Params&) {}
  ScalarField evaluate(const TriangleMesh& mesh) const override {
    const Vec3 center = minimal_enclosing_sphere(mesh.vertices).center;
    ScalarField f;
    f.values.reserve(mesh.vertex_count());
    for (const Vec3& p : mesh.vertices) f.values.push_back(distance(p, center));
    return f;
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(bounding_sphere_distance, "1.0.0") {
  registrar.add(sfx::make_mapping_plugin<BoundingSphereDistance>(
      {"bounding-sphere-distance",
       library_version,
       "Euclidean distance from the centre of the minimal enclosing sphere (paper 4.2, f2)",
       "f2(v) = |v - P_S|, where P_S is the centre of the smallest sphere enclosing all vertices "
       "(computed by CGAL with exact predicates, hence unique and independent of vertex order). "
       "Level sets are the intersections of the surface with spheres centred at P_S; max f2 is the "
       "sphere's radius. Invariances: the minimal enclosing sphere is defined by distances only, so "
       "f2 is invariant under rotations, reflections and translations; the framework normalizes "
       "the mesh into the unit sphere first, so f2 is also invariant under uniform scaling (and "
       "then max f2 = 1). Not pose invariant.",
       {}}));
}
