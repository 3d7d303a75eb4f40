// The Hausdorff distance between the formal series of two size functions: a thin adapter
// over sfx::hausdorff_distance.
#include <sfx/persistence/distances.hpp>
#include <sfx/plugin.hpp>

namespace {

class HausdorffDistance final : public sfx::Distance {
 public:
  explicit HausdorffDistance(const sfx::Params&) {}
  double evaluate(const sfx::SizeFunction& a, const sfx::SizeFunction& b) const override {
    return sfx::hausdorff_distance(a, b);
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(hausdorff, "1.0.0") {
  registrar.add(sfx::make_distance_plugin<HausdorffDistance>({
      "hausdorff",
      library_version,
      "Hausdorff distance between the cornerpoint/cornerline sets of two size functions",
      "d_H(A, B) = max(max_{p in A} min_{q in B ∪ Δ} c(p, q), max_{q in B} min_{p in A ∪ Δ} c(p, q)) with the "
      "formal series seen as sets (multiplicities ignored) and Δ the diagonal (paper §5 mentions it as an "
      "alternative metric). c between cornerpoints is the max-norm, c(point, Δ) = (y − x)/2, c between "
      "cornerlines |x − x'|, and +inf between a cornerline and a cornerpoint or Δ: it is +inf only if exactly one "
      "side has cornerlines. A pseudo-metric: 0 on size functions that differ only in multiplicities; always <= "
      "the matching distance; cheaper (O(n m), no matching).",
      {},
  }));
}
