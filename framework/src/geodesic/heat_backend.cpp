// GeodesicMethod::heat: the heat method of Crane et al. on an intrinsic Delaunay triangulation,
// with the matrices and per-face formulas of CGAL's Surface_mesh_geodesic_distances_3 (same
// Eigen SimplicialLDLT), so the values agree with CGAL's to rounding on meshes without
// cocircular edges (tests/plugins/mapping/test_heat_backend.cpp compares them).
//
// Why not CGAL's class itself: its per-query work reads every face's corners through the
// intrinsic triangulation's property maps (halfedge lookups, hash maps for vertex ids) and
// assembles the right-hand sides as sparse triplet matrices. f3 asks 48 queries per mesh, so that
// overhead dominated. Here the intrinsic geometry is read once into flat arrays; a query is two
// back-substitutions and two passes over those arrays.
//
// Why not CGAL's intrinsic triangulation either: it flips every edge whose cotan weight is
// negative, and on an edge whose quad is cocircular (the weight is 0: grids, lathe-made and CAD
// meshes; 3161 edges of SHREC 102) the sign is the rounding's, so a rotated or renumbered mesh got
// another triangulation and f3/f4 moved by 0.5% of their range, enough to change G^f. Here an
// edge is flipped only when its weight is below -1e-10: a tie keeps the mesh's own edge, which
// does not depend on the pose or the numbering.
//
// The result is clamped between two rigorous bounds of the geodesic distance to the nearest
// source: the Euclidean distance (below) and the edge-path (Dijkstra) distance (above). A clamped
// value is never farther from the truth than the heat value. The upper bound matters on long
// thin shapes (SHREC springs): with the fixed time step t = h^2 (h the mean edge length) the
// heat kernel decays like exp(-d/h) and underflows beyond ~700 edge lengths, after which the
// method returns DBL_MAX or NaN, and before that it runs ~10% long. The lower bound catches some
// of the shortcuts the method takes on very non-uniform meshes (SHREC cup 22.off: vertex areas
// differ by 35000x, heat up to 0.38 short of the exact distance).
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <CGAL/Weights/utils.h>
#include <CGAL/boost/graph/Euler_operations.h>

#include "geodesic/backend.hpp"
#include "geodesic/cgal_mesh.hpp"

namespace sfx::detail {
namespace {

using Point = CgalKernel::Point_3;
using Vector3 = CgalKernel::Vector_3;
using SparseMatrix = Eigen::SparseMatrix<double>;
using Solver = Eigen::SimplicialLDLT<SparseMatrix>;

// The intrinsic Delaunay triangulation of a mesh: its connectivity after the flips, and the
// length of every edge (by edge index; a flipped edge keeps its index).
struct IntrinsicDelaunay {
  CgalMesh tm;
  std::vector<double> length;
};

// Twice the area of a triangle of side lengths a, b, c (Heron, in the form that is stable for
// needles: sides sorted a >= b >= c), 0 if they violate the triangle inequality by rounding.
double twice_area(double a, double b, double c) {
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (b < c) std::swap(b, c);
  const double q = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return q > 0 ? 0.5 * std::sqrt(q) : 0.0;
}

// cot of the angle opposite side a in the triangle (a, b, c).
double cot_opposite(double a, double b, double c) {
  const double area2 = twice_area(a, b, c);
  return area2 > 0 ? (b * b + c * c - a * a) / (2 * area2) : 0.0;
}

constexpr double kFlipTolerance = 1e-10;  // cotan weights within this of 0 count as Delaunay

IntrinsicDelaunay intrinsic_delaunay(const TriangleMesh& mesh, const std::string& context) {
  IntrinsicDelaunay idt{to_cgal_mesh(mesh, context), {}};
  CgalMesh& tm = idt.tm;
  auto& len = idt.length;
  len.resize(tm.number_of_edges());
  double shortest = std::numeric_limits<double>::infinity();
  for (CgalMesh::Edge_index e : tm.edges()) {
    len[e.idx()] = std::sqrt(CGAL::squared_distance(tm.point(tm.vertex(e, 0)), tm.point(tm.vertex(e, 1))));
    if (len[e.idx()] > 0) shortest = std::min(shortest, len[e.idx()]);
  }
  // Intrinsic mollification (Sharp & Crane 2020), as CGAL does when a face is degenerate: the
  // smallest epsilon added to every length so that each triangle inequality holds by delta.
  bool degenerate = false;
  for (CgalMesh::Face_index f : tm.faces()) {
    const auto h = tm.halfedge(f);
    const CgalKernel::Vector_3 n = CGAL::cross_product(tm.point(tm.target(tm.next(h))) - tm.point(tm.target(h)),
                                                       tm.point(tm.target(tm.prev(h))) - tm.point(tm.target(h)));
    if (n * n == 0) degenerate = true;
  }
  if (degenerate && std::isfinite(shortest)) {
    const double delta = shortest * 1e-4;
    double epsilon = 0;
    for (CgalMesh::Halfedge_index h : tm.halfedges()) {
      if (tm.is_border(h)) continue;
      const double slack = len[tm.edge(tm.next(h)).idx()] + len[tm.edge(tm.prev(h)).idx()] - len[tm.edge(h).idx()];
      epsilon = std::max(epsilon, delta - slack);
    }
    for (double& l : len) l += epsilon;
  }

  // Flip while some edge has a negative cotan weight (beyond the tolerance); every edge is
  // checked once, and the four around a flip again. The Delaunay triangulation is unique up to
  // ties, so the order does not change the result.
  std::vector<CgalMesh::Edge_index> stack(tm.edges().begin(), tm.edges().end());
  std::reverse(stack.begin(), stack.end());
  std::vector<char> queued(tm.number_of_edges(), 1);
  auto length_of = [&](CgalMesh::Halfedge_index h) { return len[tm.edge(h).idx()]; };
  std::size_t flips = 0;
  const std::size_t max_flips = 100 * tm.number_of_edges() + 1000;
  while (!stack.empty()) {
    const CgalMesh::Edge_index e = stack.back();
    stack.pop_back();
    queued[e.idx()] = 0;
    if (tm.is_border(e)) continue;
    const CgalMesh::Halfedge_index h = tm.halfedge(e), o = tm.opposite(h);
    const double a = len[e.idx()];
    // The quad: h runs i -> j with k ahead of it in its face, o runs j -> i with l in its face.
    const double jk = length_of(tm.next(h)), ki = length_of(tm.prev(h));
    const double il = length_of(tm.next(o)), lj = length_of(tm.prev(o));
    const double weight = cot_opposite(a, jk, ki) + cot_opposite(a, il, lj);
    if (!(weight < -kFlipTolerance)) continue;
    if (tm.target(tm.next(h)) == tm.target(tm.next(o))) continue;  // k == l: a flip would fold
    // Lay the quad out in the plane (i at 0, j on the x axis, k above, l below): the new
    // diagonal's length is |k - l|.
    const double x_k = (ki * ki + a * a - jk * jk) / (2 * a), y_k = twice_area(a, jk, ki) / a;
    const double x_l = (il * il + a * a - lj * lj) / (2 * a), y_l = -twice_area(a, il, lj) / a;
    const double diagonal = std::hypot(x_k - x_l, y_k - y_l);
    if (!(diagonal > 0) || !std::isfinite(diagonal)) continue;
    CGAL::Euler::flip_edge(h, tm);
    len[e.idx()] = diagonal;
    if (++flips > max_flips)
      throw MeshError(context + "the intrinsic Delaunay flips did not terminate; the mesh is too degenerate");
    for (CgalMesh::Halfedge_index around : {tm.next(h), tm.prev(h), tm.next(o), tm.prev(o)}) {
      const auto n = tm.edge(around);
      if (!queued[n.idx()]) {
        queued[n.idx()] = 1;
        stack.push_back(n);
      }
    }
  }
  return idt;
}

// One intrinsic triangle: its corners' unknown indices and their positions in the triangle's own
// 2D layout (z = 0), plus the three cotangents used by the divergence.
struct Face {
  int i, j, k;
  Point pi, pj, pk;
  double cot_i, cot_j, cot_k;
};

class HeatBackend final : public MeshGeodesicSolver::Backend {
 public:
  explicit HeatBackend(const TriangleMesh& mesh)
      : context_(geodesic_context(mesh, GeodesicMethod::heat)), mesh_(mesh), upper_bound_(make_dijkstra_backend(mesh)) {
    try {
      build();
    } catch (const MeshError&) {
      throw;
    } catch (const std::exception& e) {
      throw MeshError(context_ + "the heat-method factorization failed (" + e.what() +
                      "); degenerate or nearly degenerate triangles are the usual cause");
    }
  }

  std::vector<double> distances(const std::vector<VertexId>& sources) override {
    const std::vector<double> heat = heat_distances(sources);
    std::vector<double> out = upper_bound_->distances(sources);
    for (std::size_t v = 0; v < out.size(); ++v) {
      const double d = heat[v];
      double& value = out[v];
      if (!(d <= value)) continue;  // above the edge-path bound, or NaN: keep the bound
      double euclidean = std::numeric_limits<double>::infinity();
      for (VertexId s : sources) euclidean = std::min(euclidean, distance(mesh_.vertices[v], mesh_.vertices[s]));
      value = std::max(d, std::min(euclidean, value));
    }
    return out;
  }

 private:
  void build() {
    const IntrinsicDelaunay idt = intrinsic_delaunay(mesh_, context_);
    const CgalMesh& tm = idt.tm;
    const int n = static_cast<int>(tm.number_of_vertices());
    // The triangulation keeps the input's vertices and their numbering: unknown i is vertex i.
    to_unknown_.resize(mesh_.vertex_count());
    for (std::size_t v = 0; v < to_unknown_.size(); ++v) to_unknown_[v] = static_cast<int>(v);

    const CgalKernel traits;
    std::vector<Eigen::Triplet<double>> cotan, mass;
    cotan.reserve(15 * tm.number_of_faces());
    mass.reserve(3 * tm.number_of_faces());
    faces_.reserve(tm.number_of_faces());
    double edge_sum = 0;
    for (CgalMesh::Face_index f : tm.faces()) {
      const auto h = tm.halfedge(f), h2 = tm.next(h), h3 = tm.next(h2);
      Face face;
      face.i = static_cast<int>(tm.target(h).idx());
      face.j = static_cast<int>(tm.target(h2).idx());
      face.k = static_cast<int>(tm.target(h3).idx());
      // Layout: corner i at the origin, j on the x axis, k above it (counter-clockwise).
      const double ij = idt.length[tm.edge(h2).idx()], jk = idt.length[tm.edge(h3).idx()],
                   ki = idt.length[tm.edge(h).idx()];
      const double x = (ki * ki + ij * ij - jk * jk) / (2 * ij);
      face.pi = Point(0, 0, 0);
      face.pj = Point(ij, 0, 0);
      face.pk = Point(x, twice_area(ij, jk, ki) / ij, 0);
      const Point &pi = face.pi, &pj = face.pj, &pk = face.pk;
      const int i = face.i, j = face.j, k = face.k;
      // Mean edge length (CGAL's summation_of_edges: the face loop starts at the third corner).
      auto half = [&](CgalMesh::Halfedge_index e) { return tm.is_border(tm.opposite(e)) ? 1.0 : 0.5; };
      edge_sum += half(h) * std::sqrt(CGAL::squared_distance(pk, pi));
      edge_sum += half(h2) * std::sqrt(CGAL::squared_distance(pi, pj));
      edge_sum += half(h3) * std::sqrt(CGAL::squared_distance(pj, pk));

      face.cot_i = CGAL::Weights::cotangent(pk, pi, pj, traits);
      cotan.emplace_back(j, k, -(1. / 2) * face.cot_i);
      cotan.emplace_back(k, j, -(1. / 2) * face.cot_i);
      cotan.emplace_back(j, j, (1. / 2) * face.cot_i);
      cotan.emplace_back(k, k, (1. / 2) * face.cot_i);
      face.cot_j = CGAL::Weights::cotangent(pk, pj, pi, traits);
      cotan.emplace_back(i, k, -(1. / 2) * face.cot_j);
      cotan.emplace_back(k, i, -(1. / 2) * face.cot_j);
      cotan.emplace_back(i, i, (1. / 2) * face.cot_j);
      cotan.emplace_back(k, k, (1. / 2) * face.cot_j);
      face.cot_k = CGAL::Weights::cotangent(pj, pk, pi, traits);
      cotan.emplace_back(i, j, -(1. / 2) * face.cot_k);
      cotan.emplace_back(j, i, -(1. / 2) * face.cot_k);
      cotan.emplace_back(i, i, (1. / 2) * face.cot_k);
      cotan.emplace_back(j, j, (1. / 2) * face.cot_k);

      const Vector3 cross = CGAL::cross_product(pj - pi, pk - pi);
      const double norm_cross = std::sqrt(cross * cross);
      mass.emplace_back(i, i, (1. / 6.) * norm_cross);
      mass.emplace_back(j, j, (1. / 6.) * norm_cross);
      mass.emplace_back(k, k, (1. / 6.) * norm_cross);
      cotan.emplace_back(i, i, 1e-8);
      cotan.emplace_back(j, j, 1e-8);
      cotan.emplace_back(k, k, 1e-8);
      faces_.push_back(face);
    }
    SparseMatrix laplace(n, n), mass_matrix(n, n);
    laplace.setFromTriplets(cotan.begin(), cotan.end());
    mass_matrix.setFromTriplets(mass.begin(), mass.end());
    laplace.makeCompressed();
    mass_matrix.makeCompressed();
    double time_step = 1. / static_cast<double>(tm.number_of_edges());
    time_step = time_step * edge_sum;
    time_step = time_step * time_step;
    const SparseMatrix heat_matrix = mass_matrix + SparseMatrix(time_step * laplace);
    heat_.compute(heat_matrix);
    if (heat_.info() != Eigen::Success)
      throw MeshError(context_ +
                      "the heat-method factorization (mass + t * cotan Laplacian) failed; "
                      "degenerate or nearly degenerate triangles are the usual cause");
    poisson_.compute(laplace);
    if (poisson_.info() != Eigen::Success)
      throw MeshError(context_ +
                      "the heat-method factorization (cotan Laplacian) failed; "
                      "degenerate or nearly degenerate triangles are the usual cause");
    gradient_.resize(faces_.size());
    rhs_.resize(n);
    divergence_.resize(n);
  }

  // The heat-method estimate of the distance to the nearest source, per input vertex.
  std::vector<double> heat_distances(const std::vector<VertexId>& sources) {
    rhs_.setZero();
    for (VertexId s : sources) rhs_[to_unknown_[s]] = 1;
    const Eigen::VectorXd u = heat_.solve(rhs_);
    for (std::size_t f = 0; f < faces_.size(); ++f) {  // normalized negative gradient of u
      const Face& t = faces_[f];
      const Vector3 v_ij = t.pj - t.pi, v_ik = t.pk - t.pi;
      const Vector3 cross = CGAL::cross_product(v_ij, v_ik);
      const double n_cross = std::sqrt(cross * cross);
      const Vector3 unit_cross = cross * (1. / n_cross);
      const double area_face = n_cross * (1. / 2);
      double u_i = std::abs(u[t.i]), u_j = std::abs(u[t.j]), u_k = std::abs(u[t.k]);
      const double r_mag = 1. / std::max(std::max(u_i, u_j), u_k);
      if (!std::isinf(r_mag)) {  // heat values of roughly unit magnitude
        u_i = u_i * r_mag;
        u_j = u_j * r_mag;
        u_k = u_k * r_mag;
      }
      Vector3 edge_sums = CGAL::cross_product(unit_cross, v_ij) * u_k;
      edge_sums = edge_sums + CGAL::cross_product(unit_cross, t.pk - t.pj) * u_i;
      edge_sums = edge_sums + CGAL::cross_product(unit_cross, t.pi - t.pk) * u_j;
      edge_sums = edge_sums * (1. / area_face);
      const double magnitude = std::sqrt(edge_sums * edge_sums);
      gradient_[f] = edge_sums * (1. / magnitude);
    }
    divergence_.setZero();
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const Face& t = faces_[f];
      const Vector3& a = gradient_[f];
      const Vector3 v_ij = t.pj - t.pi, v_ik = t.pk - t.pi, v_ji = t.pi - t.pj, v_jk = t.pk - t.pj, v_ki = t.pi - t.pk,
                    v_kj = t.pj - t.pk;
      divergence_[t.i] += (1. / 2) * ((a * v_ij) * t.cot_k + (a * v_ik) * t.cot_j);
      divergence_[t.j] += (1. / 2) * ((a * v_jk) * t.cot_i + (a * v_ji) * t.cot_k);
      divergence_[t.k] += (1. / 2) * ((a * v_ki) * t.cot_j + (a * v_kj) * t.cot_i);
    }
    const Eigen::VectorXd phi = poisson_.solve(divergence_);
    if (heat_.info() != Eigen::Success || poisson_.info() != Eigen::Success)
      throw MeshError(context_ + "the heat-method solve failed");
    // Shift so that the nearest source is at 0 (CGAL's value_at_source_set).
    std::vector<double> out(mesh_.vertex_count());
    for (std::size_t v = 0; v < out.size(); ++v) {
      const double x = phi[to_unknown_[v]];
      double best = std::numeric_limits<double>::max();
      for (VertexId s : sources) {
        const double at_source = phi[to_unknown_[s]];
        if (at_source == x) best = 0.;
        best = std::min(best, std::abs(x - at_source));
      }
      out[v] = best;
    }
    return out;
  }

  std::string context_;
  const TriangleMesh& mesh_;
  std::unique_ptr<MeshGeodesicSolver::Backend> upper_bound_;  // Dijkstra
  std::vector<int> to_unknown_;                               // input vertex -> unknown index
  std::vector<Face> faces_;
  Solver heat_, poisson_;
  std::vector<Vector3> gradient_;
  Eigen::VectorXd rhs_, divergence_;
};

}  // namespace

std::unique_ptr<MeshGeodesicSolver::Backend> make_heat_backend(const TriangleMesh& mesh) {
  return std::make_unique<HeatBackend>(mesh);
}

}  // namespace sfx::detail
