// Feature points for the curvature-geodesic mapping function f4 (paper §4.2): the tips of the
// protrusions, found with a curvature measure taken at a neighbourhood scale r (in the spirit of
// Mortara et al.'s multi-scale "Tailor" classification, paper ref. [53]).
#pragma once

#include <vector>

#include <sfx/geodesic/geodesic.hpp>
#include <sfx/mesh.hpp>
#include <sfx/scalar_field.hpp>

namespace sfx {

// Cap-likeness of the surface around each vertex at scale r (same length unit as the mesh; the
// framework normalizes meshes into the unit sphere, so r is a fraction of the bounding radius).
// For the vertex p:
//   S(p)  = the vertices reachable from p along mesh edges without leaving the open ball B(p, r);
//   P(p)  = the surface inside B(p, r) covered by the triangles incident to S(p), each triangle
//           clipped where the linear interpolation of r - |q - p| changes sign;
//   A(p)  = area of P(p); chi(p) = |S| - #edges inside S + #triangles inside S (Euler
//           characteristic: 1 iff the ball cuts out a disk, i.e. the sphere meets P in one curve);
//   c(p), n(p) = area-weighted centroid and outward normal of P(p).
//   cap(p) = max(0, 1 - A(p) / (pi r^2))  if chi(p) = 1 and (c(p) - p) . n(p) < 0 (convex),
//            0 otherwise.
// A smooth surface gives A -> pi r^2 (a sphere of any radius exactly so), hence cap ~ 0; the tip
// of a tube of radius rho << r gives A ~ 2 pi rho r, cap ~ 1 - 2 rho / r; a cone tip of half-angle
// alpha gives cap = 1 - sin(alpha). Along a tube the ball cuts an annulus (chi = 0): cap = 0.
// Needs outward-oriented triangles (counter-clockwise seen from outside). Values lie in [0, 1].
std::vector<double> protrusion_measure(const TriangleMesh& mesh, double scale);

struct ProtrusionTips {
  std::vector<VertexId> vertices;  // by decreasing cap (ties: farther from the barycenter first)
  std::vector<double> measure;     // cap(v) where it was evaluated (see below), NaN elsewhere
  bool fallback = false;           // no centre reached the threshold (see protrusion_tips)
};

// The tips of the protrusions at scale r, one per cluster of cap-like surface:
//  1. centres: a Poisson-disk subset of the vertices with spacing r/6, taken greedily in order of
//     decreasing distance from the surface barycenter (pose independent); cap is evaluated there
//     (evaluating it at every vertex costs O(n * ball) and is not needed at scale r);
//  2. every vertex belongs to its nearest centre along mesh edges; two centres are adjacent when
//     an edge joins their cells; clusters = connected groups of adjacent centres with
//     cap >= threshold, each represented by its strongest centre (larger cap; ties: farther from
//     the barycenter, then lower index);
//  3. the tip is the strongest vertex of that centre's cell and the adjacent cells;
//  4. a tip closer than r (Euclidean) to a stronger one is dropped, so one protrusion gives one
//     tip even if noise splits its cluster.
// If no centre reaches the threshold the strongest centre, refined as in 3, is the single tip
// (fallback = true), so the result is never empty. Throws ConfigError on a scale <= 0 or a
// threshold outside (0, 1].
ProtrusionTips protrusion_tips(const TriangleMesh& mesh, double scale, double threshold);

// The paper's f4 (topological distance from curvature extrema): f(v) = -min_i g(v, p_i) over the
// protrusion tips p_i, with one multi-source geodesic solve. 0 at the tips, negative elsewhere.
// Invariant under rotation and translation; under uniform scaling when scale is given relative to
// the mesh size (as it is on normalized meshes). If tips_out is given it receives the tips.
ScalarField curvature_geodesic_distance(const TriangleMesh& mesh, double scale, double threshold,
                                        GeodesicMethod method = GeodesicMethod::heat,
                                        ProtrusionTips* tips_out = nullptr);
// The same with the geodesic solver of the mesh already built (bit-identical result).
ScalarField curvature_geodesic_distance(const GeodesicSolver& solver, double scale, double threshold,
                                        ProtrusionTips* tips_out = nullptr);

}  // namespace sfx
