// Mapping function `auto-diffusion`: the auto diffusion function of Gebal, Baerentzen, Aanaes and
// Larsen (2009), from the Laplace spectrum of sfx/laplace_spectrum.hpp.
#include <cmath>
#include <string>
#include <vector>

#include <sfx/laplace_spectrum.hpp>
#include <sfx/plugin.hpp>

namespace {

using namespace sfx;

class AutoDiffusion final : public MappingFunction {
 public:
  explicit AutoDiffusion(const Params& p)
      : t_(p.get_real("t")), eigenpairs_(static_cast<std::size_t>(p.get_int("eigenpairs"))) {}
  ScalarField evaluate(const TriangleMesh& mesh) const override {
    return from_spectrum(laplace_spectrum(mesh, eigenpairs_), mesh);
  }
  // One eigensolve per mesh, shared with every spectral mapping asking for as many eigenpairs.
  ScalarField evaluate_in(const TriangleMesh& mesh, const MeshContext& context) const override {
    return from_spectrum(*shared_laplace_spectrum(context, mesh, eigenpairs_), mesh);
  }

 private:
  ScalarField from_spectrum(const LaplaceSpectrum& s, const TriangleMesh& mesh) const {
    const std::size_t k = s.count();
    const double lambda1 = s.eigenvalues[1];
    // lambda_1 ~ 0 means a second constant eigenfunction: the surface is (nearly) disconnected.
    if (!(lambda1 > 1e-9 * s.eigenvalues[static_cast<Eigen::Index>(k - 1)]))
      throw PluginError("auto-diffusion: the first non-zero Laplace eigenvalue of " +
                        (mesh.source.empty() ? std::string("the mesh") : "'" + mesh.source + "'") +
                        " is 0, so the surface is disconnected (or nearly); merge or remove its components");
    std::vector<double> weights;
    for (std::size_t i = 1; i < k; ++i)
      weights.push_back(std::exp(-s.eigenvalues[static_cast<Eigen::Index>(i)] * t_ / lambda1));
    return rescale_spectral_field(weighted_eigenfunction_squares(s, 1, k, weights), kSpectralConstantSpread);
  }

  double t_;
  std::size_t eigenpairs_;
};

}  // namespace

SFX_PLUGIN_LIBRARY(auto_diffusion, "1.0.0") {
  registrar.add(sfx::make_mapping_plugin<AutoDiffusion>(
      {"auto-diffusion",
       library_version,
       "auto diffusion function of Gebal et al. 2009 (heat kept at a point after time t / lambda_1)",
       "ADF_t(v) = sum_{i=1}^{K-1} exp(-lambda_i t / lambda_1) phi_i(v)^2, where (lambda_i, phi_i) are "
       "the K = `eigenpairs` smallest eigenpairs of the Laplace-Beltrami operator (cotangent stiffness "
       "L, lumped mass M: L phi = lambda M phi, phi_i M-orthonormal, lambda_0 = 0 with the constant "
       "phi_0, which is skipped), t = `t` in units of 1/lambda_1 (Gebal, Baerentzen, Aanaes, Larsen: "
       "Shape analysis using the auto diffusion function, SGP 2009). ADF_t(v) is the heat that stays "
       "at v at time t/lambda_1 after a unit of heat is put there, less its mean; small t picks out "
       "local protrusions, large t the extremities of the longest parts (its maxima are then those of "
       "phi_1^2). Normalized to [0, 1] as (f - min) / (max - min), or 0 everywhere when max - min is "
       "below 2% of max |f| (a sphere, up to discretization). The sum is truncated at K: the first "
       "dropped term weighs about exp(-t lambda_K / lambda_1), so small t needs more eigenpairs "
       "(t = 0.25: 40; t = 0.06: 100). Invariances: eigenpairs of the Laplace-Beltrami operator are "
       "intrinsic, so ADF is invariant under rotations, reflections, translations and isometric "
       "bending (nearly so for the pose changes of articulated shapes); the time in units of "
       "1/lambda_1 makes it scale invariant on its own (the mesh is also normalized into the unit "
       "sphere first); it does not depend on the sign or basis chosen for repeated eigenvalues. "
       "Degenerate triangles have their cotangents bounded (sfx/laplace_spectrum.hpp). An "
       "eigensolver failure is an error for that model, never a crash. The eigenpairs are computed "
       "once per mesh and shared by every spectral mapping with the same `eigenpairs`.",
       {ParamSpec::real("t", 0.25, 1e-3, 1e3, "diffusion time in units of 1/lambda_1"),
        ParamSpec::integer("eigenpairs", 40, 3, 500,
                           "number K of smallest Laplace eigenpairs computed, the constant one included; "
                           "the cost grows about linearly with K")}}));
}
