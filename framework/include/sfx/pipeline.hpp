// `sfx run`: the whole job of an experiment file, as one function of (experiment, plugins,
// options). Stages: dataset → per model (load, mapping f, skeletal graph G^f once per mapping,
// measuring φ, size function) → distance matrices → retrieval evaluation → sweep → outputs.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include <sfx/dataset.hpp>
#include <sfx/distances.hpp>
#include <sfx/experiment.hpp>
#include <sfx/retrieval.hpp>
#include <sfx/size_function.hpp>

namespace sfx {

class PluginRegistry;

struct RunOptions {
  int threads = 0;          // 0 = all cores
  std::string out_dir;      // overrides output.dir when non-empty
  bool quiet = false;
  bool strict = false;      // first model failure stops the run (exit 1)
  bool use_cache = true;
  std::function<void(const std::string&)> log;  // progress and warnings; default: stderr
};

struct ModelFailure {
  std::string model;
  std::string stage;        // load, mapping, skeleton, measuring, size-function
  std::string what;         // plugin instance, when one is involved
  std::string message;
};

struct DescriptorResult {
  Descriptor descriptor;
  std::vector<std::size_t> models;      // indices into Dataset::models with a size function
  std::vector<SizeFunction> size_functions;
  DistanceMatrix matrix;
  RetrievalMetrics metrics;             // over all of `models`
};

struct SweepEntry {
  std::string descriptor;               // Descriptor::id()
  double training_score = 0;            // the criterion on the training set
  RetrievalMetrics training, test;
};

struct SweepResult {
  bool enabled = false;
  std::string criterion;
  std::vector<std::size_t> training_models, test_models;  // indices into Dataset::models
  std::vector<SweepEntry> ranking;      // best first
  std::vector<std::string> combined_of; // descriptors merged by `combine`
  std::vector<double> combined_weights;
  RetrievalMetrics combined_test;
  DistanceMatrix combined_matrix;       // over all models of the sweep
};

struct RunResult {
  int exit_code = 0;                    // 0, 1 (failure under --strict), 3 (some models failed)
  Dataset dataset;
  std::vector<ModelFailure> failures;
  std::vector<DescriptorResult> descriptors;
  SweepResult sweep;
  std::size_t cached = 0, computed = 0; // size functions taken from / added to the cache
  std::map<std::string, double> stage_seconds;
  std::string out_dir;
};

RunResult run_experiment(const Experiment& experiment, const PluginRegistry& registry, const RunOptions& options);

// Score used to rank descriptors in a sweep (higher is better; average_rank is negated).
double criterion_value(const RetrievalScores& scores, const std::string& criterion);

}  // namespace sfx
