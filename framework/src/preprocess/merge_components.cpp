// `components: {policy: merge-by-hull}`: several closed components become one closed, outward
// oriented 2-manifold, each decision reported:
//   1. a component with no surface intersection whose vertex lies inside another one is an
//      internal shell (or cavity) and is dropped: it adds nothing to the union of the solids;
//   2. components whose surfaces intersect are united (CGAL corefine_and_compute_union);
//   3. the remaining disjoint solids are joined along the minimum spanning tree of their gaps
//      (closest vertex pairs): a bridge is the convex hull of the vertices of both sides within
//      max(gap, bridge_radius x diagonal) of the pair's end points, united with both sides; when
//      a side intersects itself (corefinement refuses it; common in real meshes) or with
//      bridge: tube, a thin tube between the nearest triangles instead (tube_join: a connected
//      sum, no boolean operation, genus kept).
// Gaps above max_gap x diagonal are refused: a bridge that long invents shape. A bridge that
// changes the genus (its hull spans a loop of the surface) is reported. The steps run in
// component order and the output soup is put in a canonical order (CGAL's own output order
// varies between runs), so the same input gives the same soup. One limit, measured: where a
// bridge hull lies flat on the surface (hull faces through the surface's own vertices) around
// cocircular vertices (UV-sphere quads), CGAL 5.5's corefinement can triangulate that contact
// differently depending on the heap state; the surface itself does not change (volume and area
// agree to 12 digits). Inputs without such ties (the tests' icospheres, SHREC) come out identical.
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/intersection.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <numeric>
#include <sfx/error.hpp>
#include <sstream>
#include <tuple>

#include "core/union_find.hpp"
#include "preprocess/merge_bridge.hpp"
#include "preprocess/steps.hpp"

namespace sfx::detail {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using SideOf = CGAL::Side_of_triangle_mesh<PmpMesh, PmpKernel>;

// Vertices each side of a bridge contributes at least (a coarse mesh may have none within the
// radius but the closest pair's end point).
constexpr std::size_t kMinBridgeSide = 10;
// Edges shorter than this fraction of the diagonal after a union are rounding artefacts.
constexpr double kShortEdge = 1e-10;

struct Part {
  std::string name;  // "component 2 (80 faces from face 120)"
  PolygonSoup piece;
  PmpMesh mesh;
  CGAL::Bbox_3 box;
  double volume6 = 0;  // six times the enclosed signed volume
  bool dropped = false;
};

// Six times the signed volume, about the first vertex (closed surfaces: any origin gives the
// same value, a near one loses less to cancellation).
double signed_volume6(const PolygonSoup& piece) {
  const Vec3 o = piece.vertices.front();
  double v = 0;
  for (const auto& f : piece.faces)
    for (std::size_t i = 1; i + 1 < f.size(); ++i)
      v += dot(piece.vertices[f[0]] - o, cross(piece.vertices[f[i]] - o, piece.vertices[f[i + 1]] - o));
  return v;
}

bool box_contains(const CGAL::Bbox_3& outer, const CGAL::Bbox_3& inner) {
  for (int c = 0; c < 3; ++c)
    if (inner.min(c) < outer.min(c) || inner.max(c) > outer.max(c)) return false;
  return true;
}

// Corefinement rounds its exact intersection points to doubles: one that nearly coincides with a
// vertex of the other surface leaves an edge of ~1e-16 diagonals, a needle the validator refuses
// as a zero-area face. Such edges are collapsed (only where the link condition keeps the topology).
std::size_t collapse_short_edges(PmpMesh& mesh, double min_length) {
  const double min2 = min_length * min_length;
  auto is_short = [&](PmpMesh::Edge_index e) {
    const auto h = mesh.halfedge(e);
    return CGAL::to_double(CGAL::squared_distance(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)))) < min2;
  };
  std::size_t collapsed = 0;
  for (bool again = true; again;) {  // each collapse removes a vertex: terminates
    again = false;
    std::vector<PmpMesh::Edge_index> candidates;
    for (const auto e : mesh.edges())
      if (is_short(e)) candidates.push_back(e);
    // By position, not by index: CGAL's output order varies between runs, the geometry does not.
    auto key = [&](PmpMesh::Edge_index e) {
      const auto h = mesh.halfedge(e);
      const auto &p = mesh.point(mesh.source(h)), &q = mesh.point(mesh.target(h));
      const auto& lo = CGAL::compare_xyz(p, q) == CGAL::SMALLER ? p : q;
      const auto& hi = &lo == &p ? q : p;
      return std::make_tuple(lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
    };
    std::sort(candidates.begin(), candidates.end(),
              [&](PmpMesh::Edge_index a, PmpMesh::Edge_index b) { return key(a) < key(b); });
    for (const auto e : candidates) {
      if (mesh.is_removed(e) || !is_short(e) || !CGAL::Euler::does_satisfy_link_condition(e, mesh)) continue;
      CGAL::Euler::collapse_edge(e, mesh);
      ++collapsed;
      again = true;
    }
  }
  mesh.collect_garbage();
  return collapsed;
}

// Connected components of a halfedge mesh (through its edges).
std::size_t component_count(const PmpMesh& mesh) {
  UnionFind parts(mesh.num_vertices());
  for (const auto e : mesh.edges()) {
    const auto h = mesh.halfedge(e);
    parts.unite(mesh.source(h), mesh.target(h));
  }
  std::size_t roots = 0;
  for (const auto v : mesh.vertices()) roots += parts.find(v) == v;
  return roots;
}

// unite() could not start because an operand intersects itself: the bridge loop falls back to a tube.
struct SelfIntersectionError : MeshError {
  using MeshError::MeshError;
};

// a := a ∪ b (b is corefined, then no longer needed); the names are for the errors. The callers
// unite solids that overlap, so the union must be one component. Returns the number of short
// edges collapsed afterwards.
std::size_t unite(PmpMesh& a, const std::string& a_name, PmpMesh& b, const std::string& b_name,
                  const std::string& context, double min_edge) {
  const std::string what = a_name + " and " + b_name;
  bool manifold = false;
  try {
    manifold = PMP::corefine_and_compute_union(a, b, a, PMP::parameters::throw_on_self_intersection(true));
  } catch (const PMP::Corefinement::Self_intersection_exception&) {
    // Thrown while the intersections are collected, before either mesh changes: name the culprit.
    std::string culprit;
    if (PMP::does_self_intersect(a)) culprit = a_name;
    if (PMP::does_self_intersect(b)) culprit += (culprit.empty() ? "" : " and ") + b_name;
    throw SelfIntersectionError(context + "cannot unite " + what + ": " + (culprit.empty() ? what : culprit) +
                                " intersects itself, which blocks the boolean union (CGAL corefinement); "
                                "repair the self-intersections (e.g. `remesh`, or fix the model), or use policy "
                                "largest");
  } catch (const CGAL::Failure_exception& e) {
    throw MeshError(context + "cannot unite " + what + ": CGAL corefinement refused the input (" + e.message() +
                    "); use policy largest");
  }
  if (!manifold)
    throw MeshError(context + "the union of " + what +
                    " is not a 2-manifold (the surfaces touch along an edge or at a vertex); move them apart or "
                    "together, or use policy largest");
  a.collect_garbage();
  const std::size_t collapsed = collapse_short_edges(a, min_edge);
  // Surfaces that only touch give a valid union in pieces (CGAL splits the pinch vertex or edge).
  if (component_count(a) != 1)
    throw MeshError(context + "the surfaces of " + what +
                    " only touch (at a vertex or along an edge), so their union is not one 2-manifold; move them "
                    "apart or make them overlap, or use policy largest");
  return collapsed;
}

// Corefinement's output order follows CGAL's internal (address-ordered) traversal, which differs
// from run to run: vertices sorted by coordinates, each face starting at its lowest index and
// faces sorted make the same surface come out as the same soup.
void canonical_order(PolygonSoup& soup) {
  const std::vector<Vec3>& v = soup.vertices;
  std::vector<VertexId> order(v.size());
  std::iota(order.begin(), order.end(), VertexId(0));
  std::stable_sort(order.begin(), order.end(), [&](VertexId a, VertexId b) {
    return std::tie(v[a].x, v[a].y, v[a].z) < std::tie(v[b].x, v[b].y, v[b].z);
  });
  std::vector<VertexId> rank(v.size());
  std::vector<Vec3> sorted(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    rank[order[i]] = static_cast<VertexId>(i);
    sorted[i] = v[order[i]];
  }
  soup.vertices = std::move(sorted);
  for (auto& face : soup.faces) {
    for (VertexId& id : face) id = rank[id];
    std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());  // keeps orientation
  }
  std::sort(soup.faces.begin(), soup.faces.end());
}

// Genus of a closed connected surface from its Euler characteristic V - E + F = 2 - 2g.
long genus_of(const PmpMesh& m) {
  const auto chi = static_cast<long>(m.number_of_vertices()) - static_cast<long>(m.number_of_edges()) +
                   static_cast<long>(m.number_of_faces());
  return (2 - chi) / 2;
}

// Three significant digits: enough to read a gap, short enough for a note.
std::string short_number(double value) {
  std::ostringstream out;
  out << std::setprecision(3) << value;
  return out.str();
}

// Whether a solid's label already lists the components united into it ("components 1+3").
bool unions_in(const std::string& label) { return label.rfind("components ", 0) == 0; }

std::string ratio(double value, double diagonal) { return short_number(diagonal > 0 ? value / diagonal : 0.0); }

}  // namespace

PolygonSoup merge_components_soup(PolygonSoup soup, const std::vector<std::size_t>& face_component, std::size_t count,
                                  const Params& params, StepReport& report) {
  const std::string context = step_context(soup, "components");
  const double diagonal = bbox_diagonal(soup.vertices);
  const double bridge_radius = params.get_real("bridge_radius") * diagonal;
  const double max_gap = params.get_real("max_gap");

  // Each component as its own soup and halfedge mesh; it must be closed to bound a solid.
  constexpr VertexId kUnused = std::numeric_limits<VertexId>::max();
  std::vector<Part> parts(count);
  std::vector<VertexId> local(soup.vertices.size(), kUnused);
  std::vector<std::size_t> first_face(count, 0);
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    Part& part = parts[face_component[f]];
    if (part.piece.faces.empty()) first_face[face_component[f]] = f;
    std::vector<VertexId> face;
    for (const VertexId v : soup.faces[f]) {
      // Vertices belong to exactly one component, so one map serves them all.
      if (local[v] == kUnused) {
        local[v] = static_cast<VertexId>(part.piece.vertices.size());
        part.piece.vertices.push_back(soup.vertices[v]);
      }
      face.push_back(local[v]);
    }
    part.piece.faces.push_back(std::move(face));
  }
  for (std::size_t c = 0; c < count; ++c) {
    Part& part = parts[c];
    part.name = "component " + std::to_string(c + 1) + " (" + std::to_string(part.piece.faces.size()) +
                " faces from face " + std::to_string(first_face[c]) + ")";
    part.piece.source = soup.source;
    part.mesh = soup_to_triangle_mesh(part.piece, context + part.name + ": ");
    if (const std::size_t borders = border_edge_count(part.mesh))
      throw MeshError(context + part.name + " is not closed (" + std::to_string(borders) +
                      " boundary edges): policy merge-by-hull unites solids, so every component must be closed; run "
                      "fill-holes before components (or use policy largest)");
    part.volume6 = signed_volume6(part.piece);
    const double extent = bbox_diagonal(part.piece.vertices);
    if (!(std::abs(part.volume6) > 1e-12 * extent * extent * extent))
      throw MeshError(context + part.name +
                      " encloses no volume (a flat or doubled sheet); remove it, or use policy largest");
    for (const auto v : part.mesh.vertices()) part.box += part.mesh.point(v).bbox();
  }

  // 1. Surface intersections (boxes first), then nesting among the pairs that do not intersect.
  std::vector<std::vector<char>> meet(count, std::vector<char>(count, 0));
  for (std::size_t a = 0; a < count; ++a)
    for (std::size_t b = a + 1; b < count; ++b)
      if (CGAL::do_overlap(parts[a].box, parts[b].box) && PMP::do_intersect(parts[a].mesh, parts[b].mesh))
        meet[a][b] = meet[b][a] = 1;
  std::vector<std::unique_ptr<SideOf>> side_of(count);  // AABB trees, built when a box contains another
  std::size_t shells = 0, faces_dropped = 0;
  for (std::size_t a = 0; a < count; ++a)
    for (std::size_t b = 0; b < count && !parts[a].dropped; ++b) {
      if (a == b || meet[a][b] || !box_contains(parts[b].box, parts[a].box)) continue;
      if (!side_of[b]) side_of[b] = std::make_unique<SideOf>(parts[b].mesh);
      if ((*side_of[b])(parts[a].mesh.point(*parts[a].mesh.vertices().begin())) != CGAL::ON_BOUNDED_SIDE) continue;
      parts[a].dropped = true;
      ++shells;
      faces_dropped += parts[a].piece.faces.size();
      report.notes.push_back("dropped " + parts[a].name + ": an internal shell, inside " + parts[b].name +
                             (parts[a].volume6 < 0 ? " (oriented inward: a cavity, now filled)" : ""));
    }
  side_of.clear();

  // The kept components, turned outward where needed (orient's `outward` does the same).
  std::size_t reoriented = 0;
  for (Part& part : parts) {
    if (part.dropped || part.volume6 > 0) continue;
    for (auto& face : part.piece.faces) std::reverse(face.begin(), face.end());
    part.mesh = soup_to_triangle_mesh(part.piece, context + part.name + ": ");
    ++reoriented;
    report.notes.push_back(part.name + " was oriented inward: reversed");
  }

  long genus_before = 0;
  for (const Part& part : parts)
    if (!part.dropped) genus_before += genus_of(part.mesh);

  // 2. Unions of the components whose surfaces intersect, group by group in index order.
  UnionFind group(count);
  for (std::size_t a = 0; a < count; ++a)
    for (std::size_t b = a + 1; b < count; ++b)
      if (meet[a][b] && !parts[a].dropped && !parts[b].dropped) group.unite(a, b);
  std::vector<std::size_t> solids;  // root part of each solid after the unions
  std::vector<std::string> label(count);
  std::size_t unions = 0, collapsed = 0;
  const double min_edge = kShortEdge * diagonal;
  for (std::size_t root = 0; root < count; ++root) {
    if (parts[root].dropped || group.find(root) != root) continue;
    solids.push_back(root);
    label[root] = parts[root].name;
    // Breadth first from the root (neighbours in index order): each member added meets the
    // union so far, so every intermediate union is one solid.
    std::vector<char> added(count, 0);
    std::vector<std::size_t> queue{root};
    added[root] = 1;
    for (std::size_t next = 0; next < queue.size(); ++next)
      for (std::size_t c = 0; c < count; ++c) {
        if (added[c] || parts[c].dropped || !meet[queue[next]][c]) continue;
        added[c] = 1;
        queue.push_back(c);
        collapsed += unite(parts[root].mesh, label[root], parts[c].mesh, parts[c].name, context, min_edge);
        parts[c].mesh.clear();
        ++unions;
        report.notes.push_back("united " + label[root] + " with " + parts[c].name + ": their surfaces intersect");
        label[root] = (unions_in(label[root]) ? label[root] : "components " + std::to_string(root + 1)) + "+" +
                      std::to_string(c + 1);
      }
  }

  // 3. Bridges along the minimum spanning tree of the closest-vertex gaps (Kruskal).
  std::size_t bridges = 0, tubes = 0;
  const bool tube_only = params.get_string("bridge") == "tube";
  double widest = 0;
  if (solids.size() > 1) {
    std::vector<std::vector<PmpPoint>> points(solids.size());
    for (std::size_t s = 0; s < solids.size(); ++s)
      for (const auto v : parts[solids[s]].mesh.vertices()) points[s].push_back(parts[solids[s]].mesh.point(v));
    UnionFind spanning(solids.size());
    std::vector<ClosestPair> edges;
    for (const ClosestPair& pair : closest_vertex_pairs(points)) {
      if (spanning.find(pair.a) == spanning.find(pair.b)) continue;
      spanning.unite(pair.a, pair.b);
      edges.push_back(pair);
    }
    for (const ClosestPair& e : edges)  // refuse before any boolean work
      if (e.gap > max_gap * diagonal)
        throw MeshError(context + label[solids[e.a]] + " and " + label[solids[e.b]] + " are " + short_number(e.gap) +
                        " apart (" + ratio(e.gap, diagonal) +
                        " of the bounding-box diagonal), above max_gap=" + format_param_value(max_gap) +
                        ": bridging objects that far apart changes the shape too much; use policy largest (or raise "
                        "max_gap)");
    // Solid s's current mesh lives in parts[solids[tree.find(s)]]; in the end all in solids[0].
    UnionFind tree(solids.size());
    for (const ClosestPair& e : edges) {
      const double radius = std::max(e.gap, bridge_radius);
      std::vector<PmpPoint> hull_points = points_near(points[e.a], e.p, radius, kMinBridgeSide);
      const std::size_t from_a = hull_points.size();
      const std::vector<PmpPoint> near_b = points_near(points[e.b], e.q, radius, kMinBridgeSide);
      hull_points.insert(hull_points.end(), near_b.begin(), near_b.end());
      const std::string what = label[solids[e.a]] + " and " + label[solids[e.b]];
      const std::size_t root_a = tree.find(e.a), root_b = tree.find(e.b);
      PmpMesh& side_a = parts[solids[root_a]].mesh;
      PmpMesh& side_b = parts[solids[root_b]].mesh;
      const long genus_sides = genus_of(side_a) + genus_of(side_b);
      const std::string gap_text = "gap " + ratio(e.gap, diagonal) + " of the diagonal";
      PmpMesh bridge;
      std::string note;
      if (!tube_only) {
        bridge = hull_of(hull_points);
        if (bridge.is_empty())
          throw MeshError(context + "the bridge between " + what +
                          " is flat (the vertices near their gap are coplanar); use policy largest");
        // Corefinement changes its operands even when it then gives up: keep them for the tube.
        const PmpMesh original_a = side_a, original_b = side_b;
        const std::string hull_name = "the bridge between " + what;
        try {
          collapsed += unite(bridge, hull_name, side_a, label[solids[e.a]], context, min_edge);
          collapsed += unite(bridge, hull_name, side_b, label[solids[e.b]], context, min_edge);
          note = "bridged " + what + ": " + gap_text + ", convex hull of " + std::to_string(from_a) + " + " +
                 std::to_string(near_b.size()) + " vertices within " + ratio(radius, diagonal) +
                 " of the diagonal (at least " + std::to_string(kMinBridgeSide) + " per side)";
        } catch (const SelfIntersectionError& error) {
          side_a = original_a;
          side_b = original_b;
          bridge.clear();
          note = std::string(error.what()).substr(context.size()) + "; joined by a tube instead";
        }
      }
      if (bridge.is_empty()) {
        bridge = tube_join(side_a, e.p, side_b, e.q, context + "the tube between " + what + ": ");
        ++tubes;
        note = (note.empty() ? "" : note + ": ") + "bridged " + what + " by a tube between their nearest triangles (" +
               gap_text + "; a connected sum, genus kept)";
      }
      const auto [kept, absorbed] = tree.unite(e.a, e.b);
      parts[solids[absorbed]].mesh.clear();
      parts[solids[kept]].mesh = std::move(bridge);
      ++bridges;
      widest = std::max(widest, e.gap);
      report.notes.push_back(note);
      // A hull glued to both sides adds no handle; one that spans a loop of the surface (between
      // two fingers, across a cup's handle) does, or fills one: say so, the size functions see it.
      if (const long genus = genus_of(parts[solids[kept]].mesh); genus != genus_sides)
        report.notes.push_back("the bridge between " + what + " changed the genus from " + std::to_string(genus_sides) +
                               " to " + std::to_string(genus) +
                               " (the hull spans a loop of the surface; a smaller bridge_radius may avoid it)");
    }
  }

  const PmpMesh& merged = parts[solids[0]].mesh;
  // Unions of closed solids are closed; anything else is a bug to report, not to pass on.
  if (const std::size_t borders = border_edge_count(merged))
    throw MeshError(context + "merge-by-hull produced an open surface (" + std::to_string(borders) +
                    " boundary edges); use policy largest and report this model");
  report.changes["shells_dropped"] = static_cast<double>(shells);
  report.changes["components_dropped"] = static_cast<double>(shells);
  report.changes["faces_dropped"] = static_cast<double>(faces_dropped);
  report.changes["components_reoriented"] = static_cast<double>(reoriented);
  report.changes["unions"] = static_cast<double>(unions);
  report.changes["bridges"] = static_cast<double>(bridges);
  report.changes["tubes"] = static_cast<double>(tubes);  // bridges made as tubes (included in bridges)
  report.changes["widest_gap_bridged"] = diagonal > 0 ? widest / diagonal : 0.0;
  report.changes["short_edges_collapsed"] = static_cast<double>(collapsed);
  report.changes["genus_before"] = static_cast<double>(genus_before);  // sum over the kept components
  report.changes["genus_after"] = static_cast<double>(genus_of(merged));
  PolygonSoup out = cgal_to_soup(merged, soup.source);
  if (unions + bridges > 0) canonical_order(out);
  return out;
}

}  // namespace sfx::detail
