// Analytic test shapes: closed, single-component, consistently oriented (CCW seen from outside)
// 2-manifold triangle meshes with controllable resolution, plus the mesh facts tests check them by.
// Shapes are returned in their natural coordinates (not normalized); use normalize_copy() for the
// unit-sphere placement the pipeline expects.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include <sfx/geometry.hpp>
#include <sfx/mesh.hpp>
#include <sfx/scalar_field.hpp>

namespace sfx::testing {

// --- Parametric shapes (good triangle quality, vertices exactly on the analytic surface) ---

// Subdivided icosahedron centred at the origin: 20 * 4^subdivisions faces (0 <= subdivisions <= 8).
TriangleMesh icosphere(int subdivisions, double radius = 1.0);

// Latitude/longitude sphere centred at the origin: `slices` around z (>= 3), `stacks` bands
// from pole to pole (>= 2); vertex rings at z = -r cos(pi i / stacks), i = 1 .. stacks-1.
TriangleMesh uv_sphere(int slices, int stacks, double radius = 1.0);

// Cylinder of `length` (>= 0) along z capped by two hemispheres of `radius`, centred at the origin:
// z spans [-length/2 - radius, length/2 + radius]. `cap_stacks` rings per hemisphere (>= 1),
// `body_stacks` bands on the cylinder (>= 1).
TriangleMesh capsule(double radius, double length, int slices = 32, int cap_stacks = 8, int body_stacks = 16);

// Torus around the z axis (lies in the xy plane), tube centre radius R > tube radius r > 0.
TriangleMesh torus(double major_radius, double minor_radius, int major_segments = 64, int minor_segments = 32);

// --- Implicit shapes (marching tetrahedra; resolution = grid cell size) ---

// phi < 0 inside, phi > 0 outside; the surface is phi = 0.
using ImplicitFunction = std::function<double(const Vec3&)>;

// Surface phi = 0 over the box [lo, hi] on a Freudenthal (6 tetrahedra per cube) grid of spacing
// `cell`. phi must be > 0 on the box boundary (throws sfx::Error otherwise). Grid values equal to 0
// count as outside (symbolic perturbation), and crossing points are kept away from grid vertices,
// so the result is always a closed, oriented 2-manifold without degenerate faces; each connected
// component of {phi < 0} gives one component.
TriangleMesh marching_tetrahedra(const ImplicitFunction& phi, const Vec3& lo, const Vec3& hi, double cell);

// A chain of `genus` (1..6) tori of tube radius 0.35 and centre radius 1 in the xy plane, centres
// at x = 2i - (genus-1), i = 0..genus-1, smoothly joined where they touch: a closed surface of
// that genus, elongated along x, symmetric in z.
TriangleMesh genus_surface(int genus, double cell = 0.08);

// A ball of `ball_radius` at the origin with `arms` (3..8) capsules of `arm_radius` leaving it
// in the xy plane at angles 2 pi i / arms, tip centres at distance `arm_length` from the origin.
// Distance from the origin increases along every arm toward its tip.
TriangleMesh star(int arms, double cell = 0.04, double ball_radius = 0.5, double arm_radius = 0.2,
                  double arm_length = 1.5);

// --- Transforms ---

// p -> scale * rotation * p + translation
struct Similarity {
  std::array<std::array<double, 3>, 3> rotation{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  Vec3 translation{0, 0, 0};
  double scale = 1.0;

  Vec3 apply(const Vec3& p) const;
};

// Uniformly random rotation (seeded, reproducible), log-uniform scale in [min_scale, max_scale],
// translation uniform in [-max_translation, max_translation]^3.
Similarity random_similarity(std::uint64_t seed, double min_scale = 0.25, double max_scale = 4.0,
                             double max_translation = 10.0);

TriangleMesh transformed(const TriangleMesh& mesh, const Similarity& similarity);

// Copy moved so that the centre of its axis-aligned bounding box is the origin and scaled so that
// the farthest vertex lies on the unit sphere; `normalization` records centre and scale.
TriangleMesh normalize_copy(const TriangleMesh& mesh);

// --- Mesh facts used by tests ---

double mesh_area(const TriangleMesh& mesh);
Vec3 area_barycenter(const TriangleMesh& mesh);      // area-weighted triangle centroids
double signed_volume(const TriangleMesh& mesh);      // > 0 for outward orientation
int euler_characteristic(const TriangleMesh& mesh);  // V - E + F
std::size_t connected_component_count(const TriangleMesh& mesh);
int mesh_genus(const TriangleMesh& mesh);  // (2 - chi) / 2, for one closed component
// Empty if the mesh is a closed, consistently oriented 2-manifold with no degenerate (zero-area
// or repeated-index) faces and no unreferenced vertex; otherwise what is wrong, with the element.
std::string manifold_problem(const TriangleMesh& mesh);

// f(v) = <p_v, direction> and f(v) = |p_v - point|.
ScalarField height_field(const TriangleMesh& mesh, const Vec3& direction);
ScalarField distance_field(const TriangleMesh& mesh, const Vec3& point);

}  // namespace sfx::testing
