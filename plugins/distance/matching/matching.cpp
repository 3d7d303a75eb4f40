// The matching distance between size functions (paper §5): a thin adapter over
// sfx::matching_distance.
#include <sfx/persistence/distances.hpp>
#include <sfx/plugin.hpp>

namespace {

class MatchingDistance final : public sfx::Distance {
 public:
  explicit MatchingDistance(const sfx::Params&) {}
  double evaluate(const sfx::SizeFunction& a, const sfx::SizeFunction& b) const override {
    return sfx::matching_distance(a, b);
  }
};

}  // namespace

SFX_PLUGIN_LIBRARY(matching, "1.0.0") {
  registrar.add(sfx::make_distance_plugin<MatchingDistance>({
      "matching",
      library_version,
      "Matching distance between size functions (bottleneck distance, max-norm)",
      "d_match(l1, l2) = min over bijections σ of max_i d(a_i, b_σ(i)) between the formal series of "
      "cornerpoints and cornerlines, each augmented with the diagonal (paper §5). Ground cost between "
      "cornerpoints: max(|x − x'|, |y − y'|); a cornerpoint may go to the diagonal at (y − x)/2. Cornerlines "
      "match only cornerlines, in sorted order, at |x − x'|; if the two size functions have a different number "
      "of cornerlines (size graphs with a different number of connected components) the distance is +inf. "
      "Exact (equals hera::bottleneckDistExact and GUDHI bottleneck_distance with e = 0). A metric: symmetric, "
      "0 exactly on equal size functions, triangle inequality; stable: |φ − ψ|∞ <= ε moves it by at most ε.",
      {},
  }));
}
