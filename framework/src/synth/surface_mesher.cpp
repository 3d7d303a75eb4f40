// CGAL Mesh_3 on an implicit function, surface only (kept alone in this translation unit: it is
// the slowest file of the concern to compile).
//
// Determinism. Mesh_3's vertices and cells carry time stamps, so the sets and maps of handles it
// keeps are ordered by creation, not by address: the result is a function of the input alone. Its
// only random source is the domain's generator of initial points, which we do not call (our own
// seeds start the mesh) and which gets a generator of its own anyway. The triangulation is the
// sequential one (Sequential_tag), so thread counts do not matter either.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_3/Mesher_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Random.h>
#include <CGAL/refine_mesh_3.h>  // parameters::manifold()

#include <functional>
#include <string>
#include <unordered_map>
#include <utility>

#include <sfx/error.hpp>

#include "synth/surface_mesher.hpp"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using FT = K::FT;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

// The implicit domain labels value < 0 as subdomain 1 and the rest as 0: the surface is patch (0, 1).
constexpr int kInside = 1;

}  // namespace

namespace sfx::synth {

TriangleMesh mesh_implicit_surface(const Field& field, const std::vector<Vec3>& seeds, const Vec3& center,
                                   double radius, const MesherSettings& settings) {
  if (seeds.size() < 4)
    throw Error("synth: the surface mesher needs at least 4 seed points, got " + std::to_string(seeds.size()));
  namespace params = CGAL::parameters;
  CGAL::Random rng(0);
  const std::function<FT(const Point&)> function = [&field](const Point& p) {
    return field.value({p.x(), p.y(), p.z()});
  };
  const Domain domain =
      Domain::create_implicit_mesh_domain(function, K::Sphere_3(Point(center.x, center.y, center.z), radius * radius),
                                          params::relative_error_bound = settings.relative_error, params::p_rng = &rng);
  // Facet criteria only: the tetrahedra are never refined, the surface is what we keep.
  const Criteria criteria(params::facet_angle = settings.angle_bound, params::facet_size = settings.radius_bound,
                          params::facet_distance = settings.distance_bound,
                          params::facet_topology = CGAL::FACET_VERTICES_ON_SURFACE);

  // Our own seeds instead of the domain's random rays from the centre, which can miss thin parts.
  C3t3 c3t3;
  Tr& tr = c3t3.triangulation();
  const Domain::Index surface_index = domain.index_from_surface_patch_index(Domain::Surface_patch_index(0, kInside));
  for (const Vec3& s : seeds) {
    const Tr::Vertex_handle v = tr.insert(Tr::Weighted_point(Point(s.x, s.y, s.z)));
    if (v == Tr::Vertex_handle()) continue;  // hidden (cannot happen with zero weights)
    c3t3.set_dimension(v, 2);
    c3t3.set_index(v, surface_index);
  }
  // Delaunay refinement only, no optimizers: they move vertices off the refined surface, and the
  // perturber and exuder only improve tetrahedra we discard. This is what
  //   refine_mesh_3(c3t3, domain, criteria, no_perturb(), no_exude(), no_odt(), no_lloyd(),
  //                 no_reset_c3t3(), manifold())
  // runs (the same meshes, byte for byte), but refine_mesh_3 also instantiates the four
  // optimizers, which made this file compile in 24 s instead of 15.
  CGAL::Mesh_3::Mesher_3<C3t3, Criteria, Domain> mesher(c3t3, domain, criteria, params::manifold().mesh_topology);
  mesher.refine_mesh();

  // Vertices numbered in order of first use; the complex's facet order is deterministic. Each
  // facet is listed with its normal leaving the inside cell when one side is inside (orient()
  // checks and completes that afterwards).
  TriangleMesh mesh;
  std::unordered_map<const void*, VertexId> index;
  auto vertex_id = [&](const Tr::Vertex_handle& v) {
    const auto [it, inserted] = index.emplace(&*v, static_cast<VertexId>(mesh.vertices.size()));
    if (inserted) {
      const Point& p = tr.geom_traits().construct_point_3_object()(v->point());
      mesh.vertices.push_back({p.x(), p.y(), p.z()});
    }
    return it->second;
  };
  mesh.triangles.reserve(c3t3.number_of_facets_in_complex());
  for (auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f) {
    const Tr::Cell_handle c = f->first;
    const int i = f->second;
    Triangle t{vertex_id(c->vertex((i + 1) & 3)), vertex_id(c->vertex((i + 2) & 3)), vertex_id(c->vertex((i + 3) & 3))};
    // The normal of (i+1, i+2, i+3) points into cell c for odd i, out of it for even i.
    const bool c_inside = c3t3.subdomain_index(c) == kInside;
    if (c_inside == (i % 2 == 1)) std::swap(t[0], t[1]);
    mesh.triangles.push_back(t);
  }
  return mesh;
}

}  // namespace sfx::synth
