// The only CGAL-facing piece of the shape generator: CGAL Mesh_3's restricted-Delaunay facet
// refinement (Boissonnat-Oudot) on an implicit field, with the manifold guarantee.
#pragma once

#include <vector>

#include <sfx/geometry.hpp>
#include <sfx/mesh.hpp>

#include "synth/implicit.hpp"

namespace sfx::synth {

struct MesherSettings {
  double radius_bound = 0.05;     // max radius of the surface Delaunay balls (facet_size: sets the
                                  // edge length)
  double distance_bound = 0.015;  // max distance from a facet's circumcentre to its Delaunay ball
                                  // centre (facet_distance: refines where the surface curves)
  double angle_bound = 30;        // min triangle angle in degrees; 30 guarantees termination
  double relative_error = 1e-6;   // surface points are bisected to this fraction of the bounding
                                  // sphere's diameter
};

// Meshes the surface field.value(p) = 0 inside the ball (center, radius), which must contain it,
// starting from `seeds` (points on the surface; each connected part needs some). The triangles
// face outward where the mesher's inside/outside labels of the tetrahedra say so; orient them
// afterwards all the same.
TriangleMesh mesh_implicit_surface(const Field& field, const std::vector<Vec3>& seeds, const Vec3& center,
                                   double radius, const MesherSettings& settings);

}  // namespace sfx::synth
