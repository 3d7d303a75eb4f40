// The p-Wasserstein distance between size functions: a thin adapter over
// sfx::wasserstein_distance.
#include <cmath>
#include <limits>
#include <string>

#include <sfx/error.hpp>
#include <sfx/persistence/distances.hpp>
#include <sfx/plugin.hpp>

namespace {

class WassersteinDistance final : public sfx::Distance {
 public:
  explicit WassersteinDistance(const sfx::Params& params) : p_(params.get_real("p")) {
    const double q = params.get_real("internal_p");
    if (q != 0 && q < 1)
      throw sfx::ConfigError("wasserstein: internal_p = " + std::to_string(q) +
                             " is not a norm; use 0 (max-norm) or a value >= 1");
    options_.internal_p = q == 0 ? std::numeric_limits<double>::infinity() : q;
  }
  double evaluate(const sfx::SizeFunction& a, const sfx::SizeFunction& b) const override {
    return sfx::wasserstein_distance(a, b, p_, options_);
  }

 private:
  double p_;
  sfx::WassersteinOptions options_;
};

}  // namespace

SFX_PLUGIN_LIBRARY(wasserstein, "1.0.0") {
  registrar.add(sfx::make_distance_plugin<WassersteinDistance>({
      "wasserstein",
      library_version,
      "p-Wasserstein distance between size functions",
      "W_p(l1, l2) = (min over bijections σ of Σ_i c(a_i, b_σ(i))^p)^(1/p) between the formal series of "
      "cornerpoints and cornerlines, each augmented with the diagonal. c between cornerpoints is the L_q norm "
      "(q = internal_p; max-norm by default, as for the matching distance); a cornerpoint goes to the diagonal "
      "at its L_q distance to it, ((y − x)/2)·2^(1/q). Cornerlines match only cornerlines, in sorted order, at "
      "|x − x'|; a different number of cornerlines gives +inf. Exact (a min-cost flow on the augmented "
      "diagrams) when the two size functions have at most 400 cornerpoints together, otherwise Hera's auction "
      "with relative error 1e-9. "
      "W_p >= W_p' for p <= p', and W_p >= the matching distance (its p = inf limit).",
      {sfx::ParamSpec::real("p", 1.0, 1.0, sfx::kMaxWassersteinP,
                            "the exponent p of the sum of costs (larger p approach the matching distance)"),
       sfx::ParamSpec::real("internal_p", 0.0, 0.0, {},
                            "ground norm L_q between cornerpoints: 0 means q = inf (the max-norm of the matching "
                            "distance; write 0, not inf), otherwise q >= 1")},
  }));
}
