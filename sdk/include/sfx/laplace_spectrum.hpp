// The low end of the Laplace-Beltrami spectrum of a triangle mesh, shared by the spectral mapping
// plugins (auto-diffusion, heat-kernel-signature, laplace-eigenfunction): the cotangent stiffness
// matrix L and the lumped (barycentric) mass matrix M, the smallest eigenpairs of L x = lambda M x
// computed by Spectra's Lanczos solver on a shift-inverted operator (one sparse Cholesky), and one
// shared copy per mesh through MeshContext::shared().
//
// Header-only, and the one SDK header that pulls in Eigen and Spectra (libeigen3-dev,
// libspectra-dev): only the plugins that need the spectrum include it, and they link
// Eigen3::Eigen (sfx_add_plugin(... LIBRARIES Eigen3::Eigen)); Spectra is header-only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Spectra/SymEigsSolver.h>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <sfx/error.hpp>
#include <sfx/geometry.hpp>
#include <sfx/mesh.hpp>
#include <sfx/plugin.hpp>
#include <sfx/scalar_field.hpp>

namespace sfx {

// The discrete Laplace-Beltrami operator: L (symmetric, positive semi-definite, rows summing to 0)
// and the diagonal of M.
struct CotanLaplacian {
  Eigen::SparseMatrix<double> stiffness;  // L_ij = -(cot a_ij + cot b_ij) / 2, L_ii = -sum_j L_ij
  Eigen::VectorXd mass;                   // M_ii = area of the triangles around i / 3
  double area = 0;                        // total surface area
  std::size_t clamped_triangles = 0;      // triangles whose cotangents were bounded (see below)
};

// Assembles L and M. Degenerate triangles: a cotangent is dot(u, v) / |u x v|, unbounded as a
// triangle's area goes to 0, so the area in the denominator is floored at 1e-5 times the sum of the
// squared edge lengths (a triangle needs an angle below ~0.002 degrees to reach the floor). That
// bounds every cotangent by 2.5e4 and keeps each triangle's stiffness block a Gram matrix over a
// positive number, hence L positive semi-definite (clamping each cotangent separately would not).
// The floored area also enters M, so every vertex of a triangle with two distinct corners gets a
// positive mass. Throws PluginError for a non-finite coordinate or a vertex with no mass.
inline CotanLaplacian cotan_laplacian(const TriangleMesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  const std::string where = mesh.source.empty() ? std::string("the mesh") : "'" + mesh.source + "'";
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3& p = mesh.vertices[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw PluginError("Laplace spectrum: vertex " + std::to_string(v) + " of " + where +
                        " has a non-finite coordinate; repair the mesh");
  }
  CotanLaplacian out;
  out.mass = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(12 * mesh.face_count());
  constexpr double kAreaFloor = 1e-5;
  for (const Triangle& t : mesh.triangles) {
    const Vec3 p[3] = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
    const Vec3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};  // e[i] is opposite corner i
    const double sum_sq = dot(e[0], e[0]) + dot(e[1], e[1]) + dot(e[2], e[2]);
    const double double_area = norm(cross(e[0], e[1]));
    const double floor = 2 * kAreaFloor * sum_sq;
    if (double_area < floor) ++out.clamped_triangles;
    const double d = std::max(double_area, floor);
    for (int i = 0; i < 3; ++i) {
      // The angle at corner i lies between -e[j] and e[k] (j, k the two other corners); its
      // cotangent weighs the opposite edge (j, k).
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      const double w = 0.5 * (-dot(e[j], e[k])) / d;
      const auto a = static_cast<Eigen::Index>(t[j]), b = static_cast<Eigen::Index>(t[k]);
      entries.emplace_back(a, b, -w);
      entries.emplace_back(b, a, -w);
      entries.emplace_back(a, a, w);
      entries.emplace_back(b, b, w);
      out.mass[static_cast<Eigen::Index>(t[i])] += d / 6;  // a third of the triangle's area
    }
    out.area += d / 2;
  }
  out.stiffness.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  out.stiffness.setFromTriplets(entries.begin(), entries.end());
  for (std::size_t v = 0; v < n; ++v)
    if (!(out.mass[static_cast<Eigen::Index>(v)] > 0))
      throw PluginError("Laplace spectrum: vertex " + std::to_string(v) + " of " + where +
                        " belongs to no triangle of positive size (mass 0); remove unreferenced or "
                        "collapsed vertices");
  return out;
}

// The `count` smallest eigenpairs of L x = lambda M x.
struct LaplaceSpectrum {
  Eigen::VectorXd eigenvalues;   // ascending; eigenvalues[0] ~ 0 (the constant eigenfunction)
  Eigen::MatrixXd eigenvectors;  // vertex_count x count, M-orthonormal: phi_i^T M phi_j = delta_ij
  Eigen::VectorXd mass;          // the diagonal of M
  double area = 0;               // total surface area (= sum of mass)
  std::size_t clamped_triangles = 0;

  std::size_t count() const { return static_cast<std::size_t>(eigenvalues.size()); }
};

struct LaplaceSpectrumOptions {
  int max_iterations = 1000;  // Lanczos restarts per solve
  double tolerance = 1e-10;   // Spectra's relative precision of the eigenvalues
  int max_deflations = 4;     // extra solves for eigenvalues the first one missed (see below)
};

namespace detail {

// Shift-and-invert operator S = (A - sigma I)^-1 of the symmetric standard problem A y = lambda y
// with A = M^-1/2 L M^-1/2 (M diagonal, y = M^1/2 x): S = M^1/2 (L - sigma M)^-1 M^1/2. For
// sigma < 0, L - sigma M is positive definite, so one sparse Cholesky (LDL^T) serves every product
// (Spectra's own sparse shift-invert would use a general LU). Optionally deflated: with Y the
// orthonormal eigenvectors already found, P S P (P = I - Y Y^T) has the same eigenpairs except
// that those of Y go to 0, so a new solve finds the ones missed.
class LaplaceShiftInvert {
 public:
  using Scalar = double;
  LaplaceShiftInvert(const Eigen::SparseMatrix<double>& stiffness, const Eigen::VectorXd& mass, double sigma)
      : sqrt_mass_(mass.cwiseSqrt()) {
    Eigen::SparseMatrix<double> shifted = stiffness;
    for (Eigen::Index v = 0; v < shifted.rows(); ++v) shifted.coeffRef(v, v) -= sigma * mass[v];
    solver_.compute(shifted);
    if (solver_.info() != Eigen::Success)
      throw std::runtime_error("the sparse Cholesky factorization of L - sigma M failed");
  }
  Eigen::Index rows() const { return sqrt_mass_.size(); }
  Eigen::Index cols() const { return sqrt_mass_.size(); }
  void deflate(const Eigen::MatrixXd* found) { found_ = found; }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    Eigen::VectorXd in = x;
    project(in);
    y = sqrt_mass_.cwiseProduct(solver_.solve(Eigen::VectorXd(sqrt_mass_.cwiseProduct(in))));
    if (found_) {
      Eigen::VectorXd out = y;
      project(out);
      y = out;
    }
  }

 private:
  void project(Eigen::VectorXd& v) const {
    if (found_ && found_->cols() > 0) v -= *found_ * (found_->transpose() * v);
  }
  Eigen::VectorXd sqrt_mass_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
  const Eigen::MatrixXd* found_ = nullptr;
};

// How many eigenvalues of L x = lambda M x lie below mu: by Sylvester's law of inertia, the number
// of negative pivots of an LDL^T factorization of L - mu M. -1 if the factorization fails.
inline Eigen::Index eigenvalues_below(const Eigen::SparseMatrix<double>& stiffness, const Eigen::VectorXd& mass,
                                      double mu) {
  Eigen::SparseMatrix<double> shifted = stiffness;
  for (Eigen::Index v = 0; v < shifted.rows(); ++v) shifted.coeffRef(v, v) -= mu * mass[v];
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(shifted);
  if (ldlt.info() != Eigen::Success || !ldlt.vectorD().allFinite()) return -1;
  return (ldlt.vectorD().array() < 0).count();
}

}  // namespace detail

// The `count` smallest eigenpairs (the constant one included) of the cotan Laplacian with lumped
// mass: Lanczos (Spectra's SymEigsSolver) on the shift-inverted operator above, at sigma = -1e-3 *
// 4 pi / area (just below the spectrum, in units where Weyl's law gives lambda_k ~ 4 pi k / area, so
// the shift scales with the mesh). Lanczos from one start vector can miss copies of a repeated
// eigenvalue (a sphere's or a surface of revolution's) and still report convergence, so the result
// is checked by counting the eigenvalues below the largest one found (Sylvester's inertia of
// L - mu M, one more factorization); missing ones are found by deflated solves. Meshes with fewer
// than 3 * count + 1 vertices are solved densely instead. Deterministic: Spectra starts from a
// fixed-seed vector, and nothing here runs threads. Throws PluginError, naming the mesh size and
// what to try, for count >= vertex count, a failed factorization, an eigensolve that does not
// converge or stays incomplete, or a non-finite result.
inline LaplaceSpectrum laplace_spectrum(const TriangleMesh& mesh, std::size_t count,
                                        const LaplaceSpectrumOptions& options = {}) {
  const std::size_t n = mesh.vertex_count();
  const std::string where = (mesh.source.empty() ? std::string("a mesh") : "'" + mesh.source + "'") + " of " +
                            std::to_string(n) + " vertices";
  if (count < 2 || count >= n)
    throw PluginError("Laplace spectrum: " + std::to_string(count) + " eigenpairs requested on " + where +
                      "; between 2 and vertex count - 1 can be computed: lower `eigenpairs` or use a finer mesh");
  CotanLaplacian op = cotan_laplacian(mesh);
  LaplaceSpectrum out;
  out.mass = op.mass;
  out.area = op.area;
  out.clamped_triangles = op.clamped_triangles;
  const auto k = static_cast<Eigen::Index>(count);
  const Eigen::VectorXd inv_sqrt_mass = op.mass.cwiseSqrt().cwiseInverse();
  Eigen::MatrixXd y;  // eigenvectors of A = M^-1/2 L M^-1/2, orthonormal
  if (n < 3 * count + 1) {
    const Eigen::MatrixXd a = inv_sqrt_mass.asDiagonal() * Eigen::MatrixXd(op.stiffness) * inv_sqrt_mass.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(a);
    if (dense.info() != Eigen::Success)
      throw PluginError("Laplace spectrum: the dense eigensolver failed on " + where +
                        "; the mesh may be badly degenerate: repair or remesh it");
    out.eigenvalues = dense.eigenvalues().head(k);
    y = dense.eigenvectors().leftCols(k);
  } else {
    constexpr double kPi = 3.14159265358979323846;
    const double sigma = -1e-3 * 4 * kPi / op.area;
    const auto fail = [&](const std::string& what) {
      return PluginError("Laplace spectrum: " + what + " on " + where +
                         "; try fewer `eigenpairs`, or repair or "
                         "remesh the mesh (needle triangles, nearly disconnected parts)");
    };
    try {
      detail::LaplaceShiftInvert shift_invert(op.stiffness, op.mass, sigma);
      Eigen::VectorXd values(0);
      y.resize(static_cast<Eigen::Index>(n), 0);
      Eigen::Index wanted = k;
      for (int round = 0;; ++round) {
        // `wanted` more eigenpairs, orthogonal to those found (none in round 0).
        const Eigen::Index room = static_cast<Eigen::Index>(n) - y.cols();
        const Eigen::Index nev = std::min(wanted, room - 1);
        const Eigen::Index ncv = std::min(room, std::max<Eigen::Index>(2 * nev + 1, nev + 20));
        shift_invert.deflate(round == 0 ? nullptr : &y);
        Spectra::SymEigsSolver<detail::LaplaceShiftInvert> solver(shift_invert, nev, ncv);
        solver.init();
        const Eigen::Index converged = solver.compute(Spectra::SortRule::LargestMagn, options.max_iterations,
                                                      options.tolerance, Spectra::SortRule::LargestAlge);
        if (solver.info() != Spectra::CompInfo::Successful || converged < nev)
          throw fail("the eigensolver did not converge (" + std::to_string(converged) + " of " + std::to_string(nev) +
                     " eigenpairs after " + std::to_string(solver.num_iterations()) + " restarts)");
        // nu = 1 / (lambda - sigma), largest first: lambda ascending.
        const Eigen::VectorXd nu = solver.eigenvalues();
        Eigen::MatrixXd vectors = solver.eigenvectors();
        if (round > 0) vectors -= y * (y.transpose() * vectors);
        vectors.colwise().normalize();
        Eigen::VectorXd merged_values(values.size() + nu.size());
        Eigen::MatrixXd merged(static_cast<Eigen::Index>(n), y.cols() + vectors.cols());
        merged_values << values, (1.0 / nu.array() + sigma).matrix();
        merged << y, vectors;
        std::vector<Eigen::Index> order(static_cast<std::size_t>(merged_values.size()));
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Eigen::Index>(i);
        std::stable_sort(order.begin(), order.end(),
                         [&](Eigen::Index a, Eigen::Index b) { return merged_values[a] < merged_values[b]; });
        const Eigen::Index kept = std::min<Eigen::Index>(k, merged_values.size());
        values.resize(kept);
        y.resize(static_cast<Eigen::Index>(n), kept);
        for (Eigen::Index i = 0; i < kept; ++i) {
          values[i] = merged_values[order[static_cast<std::size_t>(i)]];
          y.col(i) = merged.col(order[static_cast<std::size_t>(i)]);
        }
        if (!values.allFinite()) throw fail("the eigensolver returned non-finite eigenvalues");
        // Every eigenvalue clearly below the largest one kept must have been found.
        const double mu = values[kept - 1] - 1e-3 * (values[kept - 1] - values[0]);
        const Eigen::Index below = detail::eigenvalues_below(op.stiffness, op.mass, mu);
        const Eigen::Index found_below = (values.array() < mu).count();
        if (below < 0) break;  // the inertia count itself failed (mu on an eigenvalue): keep what is found
        if (below <= found_below) break;
        if (round == options.max_deflations)
          throw fail("the eigensolver missed " + std::to_string(below - found_below) +
                     " eigenvalues (repeated ones) after " + std::to_string(round + 1) + " solves");
        wanted = below - found_below;
      }
      out.eigenvalues = values;
    } catch (const PluginError&) {
      throw;
    } catch (const std::exception& e) {
      throw fail(std::string("the eigensolver failed (") + e.what() + ")");
    }
  }
  // Ascending order (the solver's sort already gives it; this keeps it whatever the path).
  std::vector<Eigen::Index> order(static_cast<std::size_t>(k));
  for (Eigen::Index i = 0; i < k; ++i) order[static_cast<std::size_t>(i)] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return out.eigenvalues[a] < out.eigenvalues[b]; });
  Eigen::VectorXd values(k);
  out.eigenvectors.resize(static_cast<Eigen::Index>(n), k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Index from = order[static_cast<std::size_t>(i)];
    values[i] = out.eigenvalues[from];
    out.eigenvectors.col(i) = inv_sqrt_mass.cwiseProduct(y.col(from));
  }
  out.eigenvalues = values;
  if (!out.eigenvalues.allFinite() || !out.eigenvectors.allFinite() ||
      out.eigenvalues[0] < -1e-6 * std::abs(out.eigenvalues[k - 1]))
    throw PluginError("Laplace spectrum: the eigensolver returned non-finite or negative eigenvalues on " + where +
                      "; the mesh may be badly degenerate: repair or remesh it");
  return out;
}

// The key under which shared_laplace_spectrum() keeps a spectrum: every parameter it depends on.
inline std::string laplace_spectrum_key(std::size_t count) {
  return "sfx.laplace-spectrum/cotan-lumped/k=" + std::to_string(count);
}

// laplace_spectrum(mesh, count) computed once per mesh and shared by every plugin and instance that
// asks for the same count (`mesh` must be the one `context` was made for).
inline std::shared_ptr<const LaplaceSpectrum> shared_laplace_spectrum(const MeshContext& context,
                                                                      const TriangleMesh& mesh, std::size_t count) {
  return context.shared<LaplaceSpectrum>(
      laplace_spectrum_key(count), [&] { return std::make_shared<LaplaceSpectrum>(laplace_spectrum(mesh, count)); });
}

// f(x) = sum_{i in [first, last)} weights[i - first] * phi_i(x)^2.
inline std::vector<double> weighted_eigenfunction_squares(const LaplaceSpectrum& spectrum, std::size_t first,
                                                          std::size_t last, const std::vector<double>& weights) {
  const auto n = spectrum.eigenvectors.rows();
  std::vector<double> f(static_cast<std::size_t>(n), 0.0);
  for (std::size_t i = first; i < last; ++i) {
    const double w = weights[i - first];
    const auto phi = spectrum.eigenvectors.col(static_cast<Eigen::Index>(i));
    for (Eigen::Index v = 0; v < n; ++v) f[static_cast<std::size_t>(v)] += w * phi[v] * phi[v];
  }
  return f;
}

// Below this relative spread a spectral mapping is constant (see rescale_spectral_field): on
// icospheres of 642 to 10242 vertices, where ADF, HKS and eigenspace sums are constant, the
// discretization leaves spreads of 0.04% to 2.9% (more for higher eigenspaces and coarser meshes);
// on the 400 SHREC 2007 meshes the least varied of ADF (t = 0.25, 2), HKS (t = 0.1, 1) and the
// eigenspace sums of lambda_1..3 spreads 26%.
constexpr double kSpectralConstantSpread = 0.02;

// The spectral mappings' rescaling, as the geodesic ones do: (f - min) / (max - min) into [0, 1],
// or 0 everywhere when max - min is at most `constant_spread` times max |f| (a spread at the level
// of the discretization error would otherwise become levels and graph nodes).
inline ScalarField rescale_spectral_field(std::vector<double> f, double constant_spread) {
  ScalarField out;
  if (f.empty()) return out;
  const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
  const double min = *lo, range = *hi - *lo;
  const bool constant = !(range > constant_spread * std::max(std::abs(*lo), std::abs(*hi)));
  for (double& x : f) x = constant ? 0.0 : (x - min) / range;
  out.values = std::move(f);
  return out;
}

}  // namespace sfx
