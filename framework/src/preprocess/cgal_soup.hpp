// Internal: PolygonSoup <-> CGAL::Surface_mesh for the PMP-based steps (stitch, fill-holes,
// remesh, from-points). Included only by those translation units.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <sfx/mesh/mesh_io.hpp>
#include <string>

namespace sfx::detail {

using PmpKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using PmpMesh = CGAL::Surface_mesh<PmpKernel::Point_3>;

// The soup as a halfedge mesh (same vertex order). Throws MeshError(context + ...) when the soup
// is not an oriented polygon mesh (non-manifold or inconsistently oriented): `orient` fixes that.
PmpMesh soup_to_cgal(const PolygonSoup& soup, const std::string& context);

// soup_to_cgal, then polygons split into triangles (what the PMP steps work on).
PmpMesh soup_to_triangle_mesh(const PolygonSoup& soup, const std::string& context);

// Back to a soup (removed elements skipped, vertices renumbered); source kept, line numbers dropped.
PolygonSoup cgal_to_soup(const PmpMesh& mesh, const std::string& source);

// Number of border halfedges (each boundary edge once).
std::size_t border_edge_count(const PmpMesh& mesh);

}  // namespace sfx::detail
