// The retrieval measures sfx reports, in one table: the evaluation computes them
// (sfx/retrieval/retrieval.hpp), and the sweep criterion, the CSV and JSON outputs and the report read them
// from here, so a measure is added in one place.
#pragma once

#include <string>
#include <vector>

#include <sfx/retrieval/retrieval.hpp>

namespace sfx {

struct Metric {
  const char* name;                // key: sweep.criterion, results.json, CSV columns
  const char* title;               // for people: report headers
  double RetrievalScores::*score;  // the mean over queries
  double QueryScores::*query;      // one query's value
  bool lower_is_better;
  bool headline;     // among the measures the sweep, robustness and report tables show
  int query_column;  // its column in queries.csv (after descriptor, model, class)
  int decimals;      // shown in the report's tables
  const char* doc;   // one line

  double value(const RetrievalScores& s) const { return s.*score; }
  // Whether a is strictly better than b (exact comparison: scores do not depend on the order of
  // the models, so equal values are true ties).
  bool better(double a, double b) const { return lower_is_better ? a < b : a > b; }
};

// Every measure, in the order of metrics.csv and results.json.
const std::vector<Metric>& retrieval_metrics();
// The headline measures, in the same order.
const std::vector<const Metric*>& headline_metrics();
// The measures in queries.csv's column order.
const std::vector<const Metric*>& query_metrics();
std::vector<std::string> metric_names();
// Throws ConfigError for an unknown name, with the closest one and the list.
const Metric& metric_named(const std::string& name);

}  // namespace sfx
