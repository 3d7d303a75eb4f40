// Stage 5 of `sfx run`, the training sweep of paper §7.4: the sweep's descriptors are ranked by
// the criterion on the training set; the top_k are also scored on the test set (the rest of the
// ranking is training evidence only).
#include <algorithm>
#include <iterator>

#include <sfx/retrieval/metrics.hpp>
#include "stages.hpp"

namespace sfx::detail {

namespace {

template <class List>
bool listed(const List& list, const std::string& id) {
  return std::find(list.begin(), list.end(), id) != list.end();
}

// The experiment descriptors the sweep ranks: the evaluated ones of its mappings x measurings x
// distances, and its shape descriptors.
std::vector<std::size_t> sweep_descriptors(const Experiment& ex, const std::vector<DescriptorResult>& descriptors) {
  std::vector<std::size_t> out;
  const SweepConfig& sw = ex.sweep;
  for (std::size_t d = 0; d < ex.descriptors.size(); ++d) {
    const auto& de = ex.descriptors[d];
    const bool in_sweep = de.is_size_function()
                              ? listed(sw.distances, de.distance) && listed(sw.mappings, de.mapping) &&
                                    listed(sw.measurings, de.measuring)
                              : !de.shape.empty() && listed(sw.shapes, de.shape);
    if (in_sweep && descriptors[d].evaluated) out.push_back(d);
  }
  if (out.empty())
    throw DataError("sweep: every descriptor of the sweep was left out (see above); nothing is left to rank");
  return out;
}

// Models every sweep descriptor has (a model that failed anywhere drops out of the sweep).
std::vector<std::size_t> common_models(const Dataset& ds, const std::vector<DescriptorResult>& descriptors,
                                       const std::vector<std::size_t>& chosen) {
  std::vector<std::size_t> common;
  for (std::size_t i = 0; i < ds.models.size(); ++i) {
    bool everywhere = true;
    for (std::size_t d : chosen)
      everywhere &= std::binary_search(descriptors[d].models.begin(), descriptors[d].models.end(), i);
    if (everywhere) common.push_back(i);
  }
  return common;
}

void split_sets(const Experiment& ex, const Dataset& ds, const std::vector<std::size_t>& common, SweepResult& sw) {
  sw.training_models = pick_training(ex.sweep, ds, common);
  if (sw.training_models.empty()) {
    sw.training_models = common;  // no training set given: rank on everything (stated in the report)
    sw.test_models = common;
    sw.held_out = false;
  } else {
    std::set_difference(common.begin(), common.end(), sw.training_models.begin(), sw.training_models.end(),
                        std::back_inserter(sw.test_models));
  }
}

RetrievalMetrics score_set(const Experiment& ex, const Dataset& ds, const DescriptorResult& res,
                           const std::vector<std::size_t>& models, bool training) {
  try {
    return evaluate_subset(res.matrix, labels_of(res, ds), positions_in(res, models), ex.evaluation);
  } catch (const DataError& err) {
    if (training)
      throw ConfigError(ex.path + ": sweep: the training set (" + std::to_string(models.size()) +
                        " models) cannot be scored: " + err.what() + "; choose at least 2 training models per class");
    throw ConfigError(ex.path + ": sweep: the test set (" + std::to_string(models.size()) +
                      " models left after training) cannot be scored: " + err.what() +
                      "; leave at least 2 models per class outside the training set");
  }
}

}  // namespace

SweepResult run_sweep(const Experiment& ex, const Dataset& ds, const std::vector<DescriptorResult>& descriptors) {
  SweepResult sw;
  sw.enabled = true;
  sw.criterion = ex.sweep.criterion;
  const Metric& criterion = metric_named(sw.criterion);
  const std::vector<std::size_t> chosen = sweep_descriptors(ex, descriptors);
  const std::vector<std::size_t> common = common_models(ds, descriptors, chosen);
  split_sets(ex, ds, common, sw);
  for (std::size_t d : chosen) {
    SweepEntry e;
    e.descriptor = descriptors[d].descriptor.id();
    e.training = score_set(ex, ds, descriptors[d], sw.training_models, true);
    e.training_score = criterion.value(e.training);
    sw.ranking.push_back(std::move(e));
  }
  std::stable_sort(sw.ranking.begin(), sw.ranking.end(), [&](const SweepEntry& a, const SweepEntry& b) {
    return criterion.better(a.training_score, b.training_score);
  });
  for (std::size_t j = 1; j < sw.ranking.size() && sw.ranking[j].training_score == sw.ranking[0].training_score; ++j)
    ++sw.selection_ties;
  for (std::size_t j = 0; j < sw.ranking.size(); ++j) {
    SweepEntry& e = sw.ranking[j];
    e.tested = j < ex.sweep.top_k;
    if (e.tested) e.test = score_set(ex, ds, descriptor_result(descriptors, e.descriptor), sw.test_models, false);
  }
  return sw;
}

}  // namespace sfx::detail
