// Stage 6 of `sfx run`, robustness (paper §7.2, Table 1): each variant copy queries the clean
// collection in place of its original, so its relevant items and class size are the original's in
// the clean run.
#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "stages.hpp"

namespace sfx::detail {

namespace {

// The original's two nearest clean distances (same class, other classes and distractors).
void nearest_of_original(const DescriptorResult& res, const std::vector<int>& labels, std::size_t q,
                         RobustnessModel& rm) {
  rm.nearest_same = rm.nearest_other = INFINITY;
  for (std::size_t j = 0; j < res.models.size(); ++j) {
    if (j == q) continue;
    const double dq = res.matrix(q, j);
    if (labels[j] == labels[q])
      rm.nearest_same = std::min(rm.nearest_same, dq);
    else
      rm.nearest_other = std::min(rm.nearest_other, dq);
  }
}

// The original's rank among every clean model in the copy's row, ties as in the evaluation: by
// index, or the expectation over the orders of the models as far from the copy as the original.
// Returns the (expected) chance that the original comes first.
double rank_original(const std::vector<double>& row, std::size_t q, TieRule ties, RobustnessModel& rm) {
  std::size_t closer_models = 0, tied = 0;
  for (std::size_t j = 0; j < row.size(); ++j)
    if (j != q) {
      closer_models += row[j] < row[q] || (ties == TieRule::index && row[j] == row[q] && j < q);
      tied += ties == TieRule::expected && row[j] == row[q];
    }
  rm.original_rank = 1 + static_cast<double>(closer_models) + 0.5 * static_cast<double>(tied);
  return closer_models == 0 ? 1.0 / static_cast<double>(tied + 1) : 0.0;
}

// One (variant, descriptor) entry: every scorable copy of the variant against the clean models.
RobustnessEntry robustness_entry(const Experiment& ex, const Dataset& ds, const RunPlan& plan, const ItemResults& items,
                                 const DescriptorResult& res, std::size_t variant, std::size_t pair) {
  const Distance& dist = *plan.distances[plan.distance_index(ex, res.descriptor.distance)];
  const auto& recall = ex.evaluation.recall_at;
  RobustnessEntry entry;
  entry.variant = ex.robustness.variants[variant].name;
  entry.descriptor = res.descriptor.id();
  const std::size_t m = res.models.size();
  std::vector<double> work(res.matrix.values);  // row q is replaced by the variant's row, then restored
  RetrievalInput in;
  in.n = m;
  in.distances = work.data();
  in.labels = labels_of(res, ds);
  in.ties = ex.evaluation.ties;
  std::vector<QueryMetrics> degraded, clean;
  double identified = 0, closer = 0, rank_sum = 0;
  for (std::size_t it = ds.models.size(); it < plan.items.size(); ++it) {
    const auto& copy = items.size_functions[it][pair];
    if (plan.items[it].variant != static_cast<int>(variant) || !copy) continue;
    const auto pos = std::lower_bound(res.models.begin(), res.models.end(), plan.items[it].model);
    if (pos == res.models.end() || *pos != plan.items[it].model) continue;  // the original failed
    const std::size_t q = static_cast<std::size_t>(pos - res.models.begin());
    RobustnessModel rm;
    rm.model = plan.items[it].model;
    nearest_of_original(res, in.labels, q, rm);
    try {
      clean.push_back(evaluate_query(in, q, recall));
    } catch (const DataError&) {
      continue;  // the rest of its class failed: nothing relevant to retrieve
    }
    std::vector<double> row(m);
    for (std::size_t j = 0; j < m; ++j) row[j] = dist.evaluate(*copy, res.size_functions[j]);
    rm.to_original = row[q];
    const double first = rank_original(row, q, ex.evaluation.ties, rm);
    std::copy(row.begin(), row.end(), work.begin() + static_cast<std::ptrdiff_t>(q * m));
    degraded.push_back(evaluate_query(in, q, recall));
    std::copy(res.matrix.values.begin() + static_cast<std::ptrdiff_t>(q * m),
              res.matrix.values.begin() + static_cast<std::ptrdiff_t>((q + 1) * m),
              work.begin() + static_cast<std::ptrdiff_t>(q * m));
    identified += first;
    closer += rm.to_original < rm.nearest_same;
    rank_sum += static_cast<double>(rm.original_rank);
    entry.models.push_back(rm);
  }
  if (!entry.models.empty()) {
    const double k = static_cast<double>(entry.models.size());
    entry.degraded = average_queries(degraded, recall);
    entry.clean = average_queries(clean, recall);
    entry.identified = identified / k;
    entry.closer_than_class = closer / k;
    entry.mean_original_rank = rank_sum / k;
  }
  return entry;
}

}  // namespace

RobustnessResult run_robustness(const Experiment& ex, const Dataset& ds, const RunPlan& plan, const ItemResults& items,
                                const std::vector<DescriptorResult>& descriptors, int threads) {
  RobustnessResult rr;
  const auto& rob = ex.robustness;
  if (rob.variants.empty()) return rr;
  rr.enabled = true;
  for (const auto& v : rob.variants) rr.variants.push_back(v.name);
  rr.variant_models.resize(rob.variants.size());
  for (std::size_t it = ds.models.size(); it < plan.items.size(); ++it) {
    RobustnessVariantModel vm;
    vm.model = plan.items[it].model;
    vm.ok = items.loaded[it] != 0;
    vm.repair = items.reports[it];
    rr.variant_models[static_cast<std::size_t>(plan.items[it].variant)].push_back(std::move(vm));
  }
  std::vector<std::size_t> chosen;
  for (std::size_t d = 0; d < ex.descriptors.size(); ++d)
    // The descriptors named, not every descriptor sharing their (mapping, measuring) pair.
    if (plan.robustness_descriptor[d] && descriptors[d].evaluated) chosen.push_back(d);
  std::vector<RobustnessEntry> entries(rob.variants.size() * chosen.size());
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, entries.size(), [&](std::size_t e) {
      const std::size_t d = chosen[e % chosen.size()];
      entries[e] = robustness_entry(ex, ds, plan, items, descriptors[d], e / chosen.size(), plan.pair_of_descriptor[d]);
    });
  });
  rr.entries = std::move(entries);
  return rr;
}

}  // namespace sfx::detail
