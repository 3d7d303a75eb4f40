// Retrieval scores of part of a collection (the sweep's training and test sets, a combined
// matrix over the models every descriptor has), in the dataset's own indices.
#include <algorithm>

#include "stages.hpp"

namespace sfx::detail {

RetrievalMetrics evaluate_subset(const DistanceMatrix& full, const std::vector<int>& labels_full,
                                 const std::vector<std::size_t>& subset, const EvaluationConfig& evaluation) {
  const std::size_t n = subset.size();
  std::vector<double> d(n * n);
  // Retrieval wants classes numbered densely within the collection it scores (a subset of 4
  // models may hold classes 18 and 19): renumber, then give per_class back its dataset indices.
  std::vector<int> present;
  for (std::size_t a = 0; a < n; ++a)
    if (labels_full[subset[a]] >= 0) present.push_back(labels_full[subset[a]]);
  std::sort(present.begin(), present.end());
  present.erase(std::unique(present.begin(), present.end()), present.end());
  std::vector<int> labels(n);
  for (std::size_t a = 0; a < n; ++a) {
    const int label = labels_full[subset[a]];
    labels[a] =
        label < 0 ? label : static_cast<int>(std::lower_bound(present.begin(), present.end(), label) - present.begin());
    for (std::size_t b = 0; b < n; ++b) d[a * n + b] = full(subset[a], subset[b]);
  }
  RetrievalInput in;
  in.n = n;
  in.distances = d.data();
  in.labels = std::move(labels);
  in.ties = evaluation.ties;
  RetrievalMetrics m = evaluate_retrieval(in, evaluation.recall_at);
  std::vector<ClassMetrics> per_class(present.empty() ? 0 : static_cast<std::size_t>(present.back()) + 1);
  for (std::size_t k = 0; k < m.per_class.size() && k < present.size(); ++k)
    per_class[static_cast<std::size_t>(present[k])] = std::move(m.per_class[k]);
  m.per_class = std::move(per_class);
  for (auto& q : m.per_query) q.query = subset[q.query];  // back to rows of `full`
  return m;
}

std::vector<int> labels_of(const DescriptorResult& res, const Dataset& ds) {
  std::vector<int> labels(res.models.size());
  for (std::size_t k = 0; k < res.models.size(); ++k) labels[k] = ds.models[res.models[k]].label;
  return labels;
}

std::vector<std::size_t> positions_in(const DescriptorResult& res, const std::vector<std::size_t>& models) {
  std::vector<std::size_t> pos;
  for (std::size_t m : models)
    pos.push_back(
        static_cast<std::size_t>(std::lower_bound(res.models.begin(), res.models.end(), m) - res.models.begin()));
  return pos;
}

const DescriptorResult& descriptor_result(const std::vector<DescriptorResult>& descriptors, const std::string& id) {
  return *std::find_if(descriptors.begin(), descriptors.end(),
                       [&](const DescriptorResult& res) { return res.descriptor.id() == id; });
}

}  // namespace sfx::detail
