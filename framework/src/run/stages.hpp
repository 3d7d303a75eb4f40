// The stages of `sfx run`. Each is a function of its inputs to its part of RunResult, with no
// state kept between calls: run.cpp calls them in order, and other drivers (a distributed run, the
// Python module) can call the same functions on their own share of the work.
//
//   prepare_dataset     experiment → Dataset (generated on first use; checked against the experiment)
//   make_plan           experiment, dataset → plugin objects, (mapping, measuring) pairs, items, cache keys
//   compute_descriptors plan → a size function per item and pair (through the cache)
//   evaluate_descriptors size functions → distance matrices and retrieval metrics per descriptor
//   run_sweep           descriptors → the §7.4 ranking on the training set, top_k on the test set
//   run_fusions         descriptors → fused descriptors, evaluated like the others (paper §8.2)
//   run_robustness      variant copies → their retrieval against the clean collection
//   write_outputs       RunResult → files (outputs.hpp)
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sfx/plugin.hpp>
#include <sfx/run/pipeline.hpp>

#include <sfx/graph/skeleton.hpp>
#include "experiment/sampling.hpp"

namespace sfx {
class DescriptorCache;
}

namespace sfx::detail {

// Messages of a run: warnings always, progress unless quiet.
struct RunLog {
  std::function<void(const std::string&)> sink;
  bool quiet = false;
  void warn(const std::string& s) const { sink(s); }
  void info(const std::string& s) const {
    if (!quiet) sink(s);
  }
};

// ---- dataset (dataset_stage.cpp)

// Generates the project's own shapes when the experiment asks for them (again if the generator
// settings changed), loads the dataset, checks it against the experiment (check_experiment_dataset)
// and warns about classes of a single model.
Dataset prepare_dataset(const Experiment& ex, const RunLog& log);

// Groups of models whose files hold the same bytes (by content hash; "" = not hashed), sorted.
std::vector<std::vector<std::string>> identical_model_groups(const Dataset& ds,
                                                             const std::vector<std::string>& content_hash);

// ---- plan (plan.cpp)

struct Pair {
  std::size_t mapping, measuring;  // indices into the experiment's instance lists
};

// One unit of per-model work: a model of the dataset, or a robustness variant's damaged copy.
struct Item {
  std::size_t model;  // index into Dataset::models
  int variant;        // -1 = the model itself, else the index of its variant
};

struct RunPlan {
  // Plugin objects, one per instance (stateless, shared by all threads).
  std::vector<std::unique_ptr<MappingFunction>> mappings;
  std::vector<std::unique_ptr<MeasuringFunction>> measurings;
  std::vector<std::unique_ptr<Distance>> distances;
  std::vector<std::unique_ptr<ShapeDescriptor>> shapes;
  // The distinct (mapping, measuring) pairs behind the descriptors: size functions do not depend
  // on the distance.
  std::vector<Pair> pairs;
  std::vector<std::size_t> pair_of_descriptor;   // per experiment descriptor (npos: not a size function)
  std::vector<std::size_t> shape_of_descriptor;  // per experiment descriptor: index into ex.shapes, or npos
  // Cache keys of the instances, with the code they run (plugin library and libsfx hashes).
  std::vector<std::string> mapping_keys, measuring_keys, shape_keys, distance_keys;
  std::string skeleton_key;
  SkeletonSettings skeleton;
  // The dataset's models first (item i is model i), then each variant's copies.
  std::vector<Item> items;
  std::vector<char> variant_pair;           // per pair: the robustness variants need it
  std::vector<char> robustness_descriptor;  // per descriptor: named by robustness.descriptors
  std::vector<PreprocessStep> preprocess;   // the experiment's preprocess steps
  std::string preprocess_key;               // their canonical form ("" = none)

  std::size_t distance_index(const Experiment& ex, const std::string& id) const;
  // "model" or "model [variant]", as failures name it.
  std::string item_name(const Experiment& ex, const Dataset& ds, std::size_t item) const;
};

// Throws ConfigError (located at the instance) when a plugin refuses its parameters.
RunPlan make_plan(const Experiment& ex, const Dataset& ds);

// ---- per-model descriptors (descriptors.cpp)

struct ItemResults {
  std::vector<std::vector<std::optional<SizeFunction>>> size_functions;   // [item][pair]
  std::vector<std::vector<std::optional<std::vector<double>>>> features;  // [item][shape descriptor]
  std::vector<std::vector<nlohmann::json>> graph_info;                    // [item][mapping]: G^f summary
  std::vector<PreprocessReport> reports;                                  // [item]
  std::vector<char> loaded;                                               // [item]
  std::vector<std::string> content_hash;                                  // [item]: of the file
  // The cache keys of what was computed from each item, which the matrices' keys are made of.
  std::vector<std::vector<std::string>> pair_keys;   // [item][pair]
  std::vector<std::vector<std::string>> shape_keys;  // [item][shape descriptor]
  std::vector<ModelFailure> failures;                // sorted by (model, stage, what)
  std::size_t cached = 0, computed = 0, graphs_cached = 0, graphs_built = 0, fields_cached = 0, fields_computed = 0;
};

// Load (and repair, or damage and repair), f per mapping, G^f once per mapping, φ and the size
// function per pair, for every item; taken from `cache` where it has them (may be null). A
// failure costs its item (or its pair) and is recorded; with options.strict the first one stops.
ItemResults compute_descriptors(const Experiment& ex, const Dataset& ds, const RunPlan& plan, DescriptorCache* cache,
                                const RunOptions& options, const RunLog& log);

// ---- distance matrices and evaluation (matrices.cpp)

struct EvaluatedDescriptors {
  std::vector<DescriptorResult> descriptors;  // every experiment descriptor, in order
  std::vector<SkippedDescriptor> skipped;
  double evaluation_seconds = 0;  // of the time, spent scoring (the rest: distances)
};

// Matrices come from `cache` (may be null) when it holds them for exactly these models' size
// functions (or feature vectors) and this distance, so a change downstream (the sweep, a fusion)
// reruns in seconds.
EvaluatedDescriptors evaluate_descriptors(const Experiment& ex, const Dataset& ds, const RunPlan& plan,
                                          const ItemResults& items, DescriptorCache* cache, int threads,
                                          const RunLog& log);

// ---- retrieval on part of a collection (evaluation.cpp)

// Scores `subset` (rows of `full`) as a collection of its own: labels renumbered densely within
// it; per_class indexed by dataset class, per_query by rows of `full`.
RetrievalMetrics evaluate_subset(const DistanceMatrix& full, const std::vector<int>& labels_full,
                                 const std::vector<std::size_t>& subset, const EvaluationConfig& evaluation);

// The dataset labels of a descriptor's models.
std::vector<int> labels_of(const DescriptorResult& res, const Dataset& ds);

// Positions of `models` (dataset indices, each one of res.models) in res.models.
std::vector<std::size_t> positions_in(const DescriptorResult& res, const std::vector<std::size_t>& models);

// ---- sweep (sweep.cpp) and fusion (fusion.cpp)

// The descriptors of the sweep ranked on the training set; the top_k scored on the test set.
SweepResult run_sweep(const Experiment& ex, const Dataset& ds, const std::vector<DescriptorResult>& descriptors);

// The fused descriptors of the experiment's `fusion:` section, evaluated like any other (over the
// models every member has), with their members, weights and (with a sweep) training and test scores.
struct FusedDescriptors {
  std::vector<FusionResult> fusions;
  std::vector<DescriptorResult> descriptors;  // one per fusion that could be evaluated
};
FusedDescriptors run_fusions(const Experiment& ex, const Dataset& ds, const std::vector<DescriptorResult>& descriptors,
                             const SweepResult& sweep, int threads, const RunLog& log);

// The evaluated descriptor with this id (it must be there).
const DescriptorResult& descriptor_result(const std::vector<DescriptorResult>& descriptors, const std::string& id);

// ---- robustness (robustness.cpp)

RobustnessResult run_robustness(const Experiment& ex, const Dataset& ds, const RunPlan& plan, const ItemResults& items,
                                const std::vector<DescriptorResult>& descriptors, int threads);

}  // namespace sfx::detail
