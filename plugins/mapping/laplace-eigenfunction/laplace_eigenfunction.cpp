// Mapping function `laplace-eigenfunction`: the squared k-th Laplace eigenfunction, summed over the
// eigenspace of lambda_k so that it does not depend on the basis the solver picked.
#include <cmath>
#include <string>
#include <vector>

#include <sfx/error.hpp>
#include <sfx/laplace_spectrum.hpp>
#include <sfx/plugin.hpp>

namespace {

using namespace sfx;

class LaplaceEigenfunction final : public MappingFunction {
 public:
  explicit LaplaceEigenfunction(const Params& p)
      : k_(static_cast<std::size_t>(p.get_int("k"))),
        eigenpairs_(static_cast<std::size_t>(p.get_int("eigenpairs"))),
        tolerance_(p.get_real("tolerance")) {
    // At least one eigenvalue past lambda_k is needed to see where its eigenspace ends.
    if (k_ + 2 > eigenpairs_)
      throw ConfigError("laplace-eigenfunction: k = " + std::to_string(k_) + " needs eigenpairs >= k + 2 = " +
                        std::to_string(k_ + 2) + ", got " + std::to_string(eigenpairs_) + "; raise `eigenpairs`");
  }
  ScalarField evaluate(const TriangleMesh& mesh) const override {
    return from_spectrum(laplace_spectrum(mesh, eigenpairs_), mesh);
  }
  // One eigensolve per mesh, shared with every spectral mapping asking for as many eigenpairs.
  ScalarField evaluate_in(const TriangleMesh& mesh, const MeshContext& context) const override {
    return from_spectrum(*shared_laplace_spectrum(context, mesh, eigenpairs_), mesh);
  }

 private:
  ScalarField from_spectrum(const LaplaceSpectrum& s, const TriangleMesh& mesh) const {
    const auto lambda = [&](std::size_t i) { return s.eigenvalues[static_cast<Eigen::Index>(i)]; };
    // The eigenspace of lambda_k: the run of consecutive eigenvalues around it whose relative gaps
    // are at most `tolerance` (0 is never part of it: lambda_1 > 0 on a connected surface).
    const auto close = [&](std::size_t a, std::size_t b) { return lambda(b) - lambda(a) <= tolerance_ * lambda(b); };
    std::size_t first = k_, last = k_ + 1;
    while (first > 1 && close(first - 1, first)) --first;
    while (last < s.count() && close(last - 1, last)) ++last;
    if (last == s.count())
      throw PluginError("laplace-eigenfunction: the eigenspace of lambda_" + std::to_string(k_) + " of " +
                        (mesh.source.empty() ? std::string("the mesh") : "'" + mesh.source + "'") +
                        " extends to the last of the " + std::to_string(s.count()) +
                        " eigenpairs computed, so it may be incomplete; raise `eigenpairs`");
    const std::vector<double> ones(last - first, 1.0);
    return rescale_spectral_field(weighted_eigenfunction_squares(s, first, last, ones), kSpectralConstantSpread);
  }

  std::size_t k_, eigenpairs_;
  double tolerance_;
};

}  // namespace

SFX_PLUGIN_LIBRARY(laplace_eigenfunction, "1.0.0") {
  registrar.add(sfx::make_mapping_plugin<LaplaceEigenfunction>(
      {"laplace-eigenfunction",
       library_version,
       "squared k-th Laplace-Beltrami eigenfunction, summed over the eigenspace of lambda_k",
       "f(v) = sum_{j in E_k} phi_j(v)^2, where (lambda_j, phi_j) are the smallest eigenpairs of the "
       "Laplace-Beltrami operator (cotangent stiffness L, lumped mass M: L phi = lambda M phi, phi_j "
       "M-orthonormal, lambda_0 = 0 the constant), k = `k` >= 1, and E_k the indices of the eigenspace "
       "of lambda_k: the run of consecutive eigenvalues around lambda_k whose relative gaps "
       "(lambda_{j+1} - lambda_j) / lambda_{j+1} are at most `tolerance`. An eigenfunction is defined "
       "only up to its sign, and only when its eigenvalue is simple: for a simple lambda_k, f = "
       "phi_k^2, which does not depend on the sign; for a repeated one (symmetric shapes: a sphere's "
       "lambda = l (l + 1) has 2l + 1 eigenfunctions) the solver's basis of the eigenspace is "
       "arbitrary, but the sum of squares over an orthonormal basis is the same for every basis, and "
       "nearly repeated eigenvalues (nearly symmetric shapes, whose eigenfunctions swap under small "
       "deformations) are grouped the same way. On a sphere, where that sum is constant, f is 0. "
       "Normalized to [0, 1] as (f - min) / (max - min), or 0 everywhere when max - min is below 2% "
       "of max |f|. phi_1^2 (the Fiedler vector squared) is large at the two ends of a shape's longest "
       "extent and 0 on the nodal line between them. Invariances: eigenpairs of the Laplace-Beltrami "
       "operator are intrinsic, so f is invariant under rotations, reflections, translations and "
       "isometric bending (nearly so for pose changes, as long as the order of the eigenvalues does "
       "not change), and scale invariant (eigenfunctions of a scaled surface are scaled copies, and the "
       "normalization removes the factor; the mesh is also normalized into the unit sphere first). An error for that "
       "model if the eigenspace reaches the "
       "last eigenpair computed (raise `eigenpairs`) or the eigensolver fails, never a crash. The "
       "eigenpairs are computed once per mesh and shared by every spectral mapping with the same "
       "`eigenpairs`.",
       {ParamSpec::integer("k", 1, 1, 498, "index of the eigenvalue (1 = the first non-zero one)"),
        ParamSpec::integer("eigenpairs", 40, 3, 500,
                           "number of smallest Laplace eigenpairs computed, the constant one included; at "
                           "least k + 2"),
        ParamSpec::real("tolerance", 0.01, 0.0, 0.5,
                        "relative gap at or below which consecutive eigenvalues count as one repeated "
                        "eigenvalue")}}));
}
