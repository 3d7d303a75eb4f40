// Mapping function `heat-kernel-signature`: the heat kernel signature of Sun, Ovsjanikov and Guibas
// (2009) at one scale-normalized time, from the Laplace spectrum of sfx/laplace_spectrum.hpp.
#include <cmath>
#include <string>
#include <vector>

#include <sfx/laplace_spectrum.hpp>
#include <sfx/plugin.hpp>

namespace {

using namespace sfx;

constexpr double kPi = 3.14159265358979323846;

class HeatKernelSignature final : public MappingFunction {
 public:
  explicit HeatKernelSignature(const Params& p)
      : t_(p.get_real("t")), eigenpairs_(static_cast<std::size_t>(p.get_int("eigenpairs"))) {}
  ScalarField evaluate(const TriangleMesh& mesh) const override {
    return from_spectrum(laplace_spectrum(mesh, eigenpairs_));
  }
  // One eigensolve per mesh, shared with every spectral mapping asking for as many eigenpairs.
  ScalarField evaluate_in(const TriangleMesh& mesh, const MeshContext& context) const override {
    return from_spectrum(*shared_laplace_spectrum(context, mesh, eigenpairs_));
  }

 private:
  ScalarField from_spectrum(const LaplaceSpectrum& s) const {
    // Time on the surface scaled to area 4 pi: lambda * area / (4 pi) is scale invariant.
    const double time = t_ * s.area / (4 * kPi);
    const std::size_t k = s.count();
    std::vector<double> weights;
    for (std::size_t i = 1; i < k; ++i)
      weights.push_back(std::exp(-s.eigenvalues[static_cast<Eigen::Index>(i)] * time));
    // i = 0 adds the constant 1 / area, which the rescaling removes: summed from i = 1.
    return rescale_spectral_field(weighted_eigenfunction_squares(s, 1, k, weights), kSpectralConstantSpread);
  }

  double t_;
  std::size_t eigenpairs_;
};

}  // namespace

SFX_PLUGIN_LIBRARY(heat_kernel_signature, "1.0.0") {
  registrar.add(sfx::make_mapping_plugin<HeatKernelSignature>(
      {"heat-kernel-signature",
       library_version,
       "heat kernel signature of Sun et al. 2009 at a time normalized by the surface area",
       "HKS_t(v) = k_t(v, v) = sum_{i=0}^{K-1} exp(-lambda_i t A / (4 pi)) phi_i(v)^2 (Sun, Ovsjanikov, "
       "Guibas: A concise and provably informative multi-scale signature based on heat diffusion, SGP "
       "2009), where (lambda_i, phi_i) are the K = `eigenpairs` smallest eigenpairs of the "
       "Laplace-Beltrami operator (cotangent stiffness L, lumped mass M: L phi = lambda M phi, phi_i "
       "M-orthonormal), A the surface area and t = `t`: the time of the surface scaled to the area of "
       "the unit sphere (4 pi), on which lambda_i = l (l + 1) and, by Weyl's law, lambda_i A / (4 pi) ~ "
       "i on any surface. The i = 0 term is the constant 1/A; it is part of the definition but cancels "
       "in the normalization, so it is left out of the sum (and of the constancy test). Normalized to "
       "[0, 1] as (f - min) / (max - min), or 0 everywhere when max - min is below 2% of max |f| (a "
       "sphere, up to discretization). Unlike auto-diffusion, whose time is in units of 1/lambda_1 "
       "and so adapts to each shape's first mode, the time here is the same for all shapes of equal "
       "area: a long thin shape and a compact one are seen at the same scale. Small t is local (the "
       "HKS then grows with the Gaussian curvature), large t global. The sum is "
       "truncated at K: the first dropped term weighs about exp(-t K) (t = 0.25, K = 40: 5e-5), so "
       "small t needs more eigenpairs. Invariances: the eigenpairs and the area are intrinsic, so HKS is invariant "
       "under "
       "rotations, reflections, translations and isometric bending (nearly so for the pose changes "
       "of articulated shapes); the area-normalized time makes it scale invariant on its own (the "
       "mesh is also normalized into the unit sphere first, but that normalization depends on the "
       "pose, the area does not); it does not depend on the sign or basis chosen for repeated "
       "eigenvalues. Degenerate triangles have their cotangents bounded (sfx/laplace_spectrum.hpp). "
       "An eigensolver failure is an error for that model, never a crash. The eigenpairs are "
       "computed once per mesh and shared by every spectral mapping with the same `eigenpairs`.",
       {ParamSpec::real("t", 0.25, 1e-3, 1e3, "diffusion time on the surface scaled to area 4 pi"),
        ParamSpec::integer("eigenpairs", 40, 3, 500,
                           "number K of smallest Laplace eigenpairs computed, the constant one included; "
                           "the cost grows about linearly with K")}}));
}
