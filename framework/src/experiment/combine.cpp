// sweep.combine (beyond the paper, its §8.2): the top-k descriptors' distances, each divided by
// its mean finite training distance, mixed with weights chosen on the training set.
#include <algorithm>
#include <cmath>
#include <functional>

#include <sfx/metrics.hpp>

#include "stages.hpp"

namespace sfx::detail {

namespace {

// The sweep's view of the models every member has: normalised matrices and the training and
// test positions among `common`.
struct Mixture {
  std::size_t count = 0;                       // |common|
  std::vector<std::vector<double>> normalized;  // per member, count x count
  std::vector<int> labels;
  std::vector<std::size_t> train, test;         // positions in common

  DistanceMatrix mix(const std::vector<double>& w) const {
    DistanceMatrix m;
    m.count = count;
    m.values.assign(count * count, 0.0);
    for (std::size_t j = 0; j < normalized.size(); ++j)
      if (w[j] > 0)
        for (std::size_t e = 0; e < count * count; ++e) m.values[e] += w[j] * normalized[j][e];
    return m;
  }
};

// A member's distances over `common`, divided by its mean finite distance between training models.
std::vector<double> normalized_over(const DescriptorResult& part, const std::vector<std::size_t>& common,
                                    const std::vector<std::size_t>& training) {
  const auto pos = positions_in(part, common);
  const auto tpos = positions_in(part, training);
  double sum = 0;
  std::size_t cnt = 0;
  for (std::size_t a : tpos)
    for (std::size_t b : tpos)
      if (a != b && std::isfinite(part.matrix(a, b))) sum += part.matrix(a, b), ++cnt;
  const double scale = (cnt && sum > 0) ? sum / cnt : 1.0;
  const std::size_t c = common.size();
  std::vector<double> out(c * c);
  for (std::size_t a = 0; a < c; ++a)
    for (std::size_t b = 0; b < c; ++b) out[a * c + b] = part.matrix(pos[a], pos[b]) / scale;
  return out;
}

// Weights on the simplex in steps of 1/10, the best training score winning (by more than rounding).
std::vector<double> grid_weights(const Experiment& ex, const Mixture& mixture, const Metric& criterion) {
  const std::size_t k = mixture.normalized.size();
  std::vector<double> best_w(k, 1.0 / k);
  double best = -INFINITY;
  std::vector<int> q(k, 0);
  std::function<void(std::size_t, int)> search = [&](std::size_t j, int left) {
    if (j + 1 == k) {
      q[j] = left;
      std::vector<double> w(k);
      for (std::size_t x = 0; x < k; ++x) w[x] = q[x] / 10.0;
      // Oriented so that higher is better.
      const double value =
          criterion.value(evaluate_subset(mixture.mix(w), mixture.labels, mixture.train, ex.evaluation));
      const double s = criterion.lower_is_better ? -value : value;
      if (s > best + 1e-12) best = s, best_w = w;
      return;
    }
    for (int v = left; v >= 0; --v) {
      q[j] = v;
      search(j + 1, left - v);
    }
  };
  search(0, 10);
  return best_w;
}

// Proportional to the training score (to its inverse when lower is better).
std::vector<double> merit_weights(const SweepResult& sw, std::size_t k, const Metric& criterion) {
  auto merit = [&](std::size_t j) {
    const double v = sw.ranking[j].training_score;
    return std::max(1e-9, criterion.lower_is_better ? 1.0 / std::max(v, 1e-9) : v);
  };
  double total = 0;
  for (std::size_t j = 0; j < k; ++j) total += merit(j);
  std::vector<double> w(k);
  for (std::size_t j = 0; j < k; ++j) w[j] = merit(j) / total;
  return w;
}

}  // namespace

void combine_top(const Experiment& ex, const Dataset& ds, const std::vector<DescriptorResult>& descriptors,
                 const std::vector<std::size_t>& common, SweepResult& sw, const RunLog& log) {
  const std::size_t k = std::min(ex.sweep.combine_top_k, sw.ranking.size());
  if (ex.sweep.combine_top_k >= 2 && k < 2)
    log.warn("sfx: warning: sweep.combine asks for the top " + std::to_string(ex.sweep.combine_top_k) +
             " descriptors, but the sweep ranks only " + std::to_string(k) + "; no combined descriptor is made");
  if (k < 2) return;
  const Metric& criterion = metric_named(sw.criterion);
  Mixture mixture;
  mixture.count = common.size();
  for (std::size_t j = 0; j < k; ++j) {
    sw.combined_of.push_back(sw.ranking[j].descriptor);
    mixture.normalized.push_back(
        normalized_over(descriptor_result(descriptors, sw.ranking[j].descriptor), common, sw.training_models));
  }
  for (std::size_t a = 0; a < common.size(); ++a) {
    mixture.labels.push_back(ds.models[common[a]].label);
    if (std::binary_search(sw.training_models.begin(), sw.training_models.end(), common[a])) mixture.train.push_back(a);
    if (std::binary_search(sw.test_models.begin(), sw.test_models.end(), common[a])) mixture.test.push_back(a);
  }
  sw.combined_weights = k <= 4 ? grid_weights(ex, mixture, criterion) : merit_weights(sw, k, criterion);
  sw.combined_matrix = mixture.mix(sw.combined_weights);
  sw.combined_test = evaluate_subset(sw.combined_matrix, mixture.labels, mixture.test, ex.evaluation);
  sw.combined_training = evaluate_subset(sw.combined_matrix, mixture.labels, mixture.train, ex.evaluation);
}

}  // namespace sfx::detail
