#include <sfx/retrieval/metrics.hpp>

#include <algorithm>

#include <sfx/core/text.hpp>
#include <sfx/error.hpp>

namespace sfx {

const std::vector<Metric>& retrieval_metrics() {
  static const std::vector<Metric> table = {
      {"pr_area", "PR area", &RetrievalScores::pr_area, &QueryScores::pr_area, false, true, 5, 3,
       "area under the interpolated precision-recall curve"},
      {"nn", "NN", &RetrievalScores::nn, &QueryScores::nn, false, true, 0, 3,
       "nearest neighbour: the first result is of the query's class"},
      {"ft", "FT", &RetrievalScores::first_tier, &QueryScores::first_tier, false, true, 1, 3,
       "first tier: share of the class among the first C-1 results"},
      {"st", "ST", &RetrievalScores::second_tier, &QueryScores::second_tier, false, true, 2, 3,
       "second tier: share of the class among the first 2(C-1) results"},
      {"e", "E", &RetrievalScores::e_measure, &QueryScores::e_measure, false, true, 3, 3,
       "E-measure of the first 32 results"},
      {"dcg", "DCG", &RetrievalScores::dcg, &QueryScores::dcg, false, true, 4, 3,
       "discounted cumulative gain, normalised by the ideal list's"},
      {"average_rank", "avg rank", &RetrievalScores::average_rank, &QueryScores::average_rank, true, false, 6, 1,
       "mean rank of the relevant models (paper Fig. 15a; lower is better)"},
      {"last_place", "last place", &RetrievalScores::last_place, &QueryScores::last_place, false, false, 7, 3,
       "1 - (rank of the last relevant model - R) / (N - R) (paper Fig. 15b)"},
  };
  return table;
}

// Both views are built once: the CSV writers ask for them on every row.
const std::vector<const Metric*>& headline_metrics() {
  static const std::vector<const Metric*> out = [] {
    std::vector<const Metric*> v;
    for (const auto& m : retrieval_metrics())
      if (m.headline) v.push_back(&m);
    return v;
  }();
  return out;
}

const std::vector<const Metric*>& query_metrics() {
  static const std::vector<const Metric*> out = [] {
    std::vector<const Metric*> v;
    for (const auto& m : retrieval_metrics()) v.push_back(&m);
    std::sort(v.begin(), v.end(), [](const Metric* a, const Metric* b) { return a->query_column < b->query_column; });
    return v;
  }();
  return out;
}

std::vector<std::string> metric_names() {
  std::vector<std::string> out;
  for (const auto& m : retrieval_metrics()) out.push_back(m.name);
  return out;
}

const Metric& metric_named(const std::string& name) {
  for (const auto& m : retrieval_metrics())
    if (name == m.name) return m;
  const auto names = metric_names();
  throw ConfigError("unknown measure '" + name + "'" + did_you_mean(name, names) +
                    " (valid: " + join_alternatives(names, ", ") + ")");
}

}  // namespace sfx
