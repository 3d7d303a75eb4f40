// What `sfx run` produces: per descriptor its models, matrix and metrics; the sweep; the fused
// descriptors; the robustness study; failures. Plain data, read by the outputs and the report
// (which need nothing else of the pipeline).
#pragma once

#include <map>
#include <string>
#include <vector>

#include <sfx/experiment/dataset.hpp>
#include <sfx/experiment/experiment.hpp>
#include <sfx/persistence/distances.hpp>
#include <sfx/preprocess/preprocess.hpp>
#include <sfx/retrieval/retrieval.hpp>
#include <sfx/size_function.hpp>

namespace sfx {

struct ModelFailure {
  std::string model;
  std::string stage;  // load, variant, mapping, skeleton, measuring
  std::string what;   // for messages: the instance involved ("f1", "area on f1", a variant's name)
  std::string message;
  std::string instance;  // the failing mapping or measuring instance's id, or the variant's name
  std::string plugin;    // that instance's plugin, when a plugin failed
  std::string mapping;   // the mapping instance whose G^f was involved (skeleton, measuring)
};

struct DescriptorResult {
  Descriptor descriptor;
  std::vector<std::size_t> models;           // indices into Dataset::models it ranks (sorted)
  std::vector<SizeFunction> size_functions;  // per model, for a size-function descriptor (else empty)
  DistanceMatrix matrix;
  RetrievalMetrics metrics;  // over all of `models`
  // false: too few models kept a size function to score any query (a plugin failed on nearly
  // all of them); such a descriptor is left out of the sweep, the robustness study and the outputs.
  bool evaluated = true;
};

struct SkippedDescriptor {
  std::string descriptor;  // Descriptor::id()
  std::size_t models = 0;  // models with a size function
  std::string reason;
  std::string retrieval_error;  // what evaluate_retrieval() said
};

struct SweepEntry {
  std::string descriptor;     // Descriptor::id()
  double training_score = 0;  // the criterion's value on the training set
  RetrievalMetrics training, test;
  bool tested = true;  // among sweep.top_k: reported on the test set
};

struct SweepResult {
  bool enabled = false;
  std::string criterion;
  std::vector<std::size_t> training_models, test_models;  // indices into Dataset::models
  bool held_out = true;                                   // false: no training set given, both sets are every model
  std::vector<SweepEntry> ranking;                        // best first; ties in experiment order
  std::size_t selection_ties = 0;                         // descriptors after the first with the same training score
};

// A fused descriptor (`fusion:`): its matrix and metrics are in `result` (over the models every
// member has), as for any descriptor.
struct FusionResult {
  std::string id;
  std::vector<std::string> members;  // descriptor ids
  std::vector<double> weights;       // one per member, summing to 1
  std::string normalize, weighting;  // as configured ("learned" may have fallen back to equal)
  std::string weights_chosen;        // how: "equal", "score^p" (p chosen on training), or why it fell back
  bool tested = false;               // with a sweep: training and test scores below
  RetrievalMetrics training, test;
};

// Robustness (paper §7.2, Table 1): a variant copy v of model q, retrieved against the clean models.
struct RobustnessModel {
  std::size_t model = 0;     // index into Dataset::models
  double to_original = 0;    // d(v, q)
  double nearest_same = 0;   // min d(q, j) over the other clean models j of q's class (+inf if none)
  double nearest_other = 0;  // min d(q, j) over clean models of other classes and distractors
  double original_rank = 0;  // rank of q in v's result list over all clean models (1 = identified;
                             // under TieRule::expected, the expected rank when others tie with q)
};

struct RobustnessEntry {
  std::string variant, descriptor;
  std::vector<RobustnessModel> models;
  // v queries the clean collection with q left out, so its class size and relevant items are
  // exactly q's in the clean run: `clean` scores the same queries without damage.
  RetrievalScores degraded, clean;
  double identified = 0;         // fraction with original_rank == 1 (expected fraction under ties)
  double closer_than_class = 0;  // fraction with to_original < nearest_same (Table 1's claim)
  double mean_original_rank = 0;
};

struct RobustnessVariantModel {
  std::size_t model = 0;
  bool ok = false;          // false: degrading or repairing failed (see RunResult::failures)
  PreprocessReport repair;  // what the variant's preprocess steps changed
};

struct RobustnessResult {
  bool enabled = false;
  std::vector<std::string> variants;
  std::vector<std::vector<RobustnessVariantModel>> variant_models;  // per variant
  std::vector<RobustnessEntry> entries;                             // variant-major, descriptors in experiment order
};

struct RunResult {
  int exit_code = 0;  // 0, 1 (failure under --strict), 3 (some models or descriptors failed)
  Dataset dataset;
  std::vector<ModelFailure> failures;
  std::vector<DescriptorResult> descriptors;  // the evaluated ones, in experiment order
  std::vector<SkippedDescriptor> skipped;     // descriptors that could not be evaluated
  SweepResult sweep;
  std::vector<FusionResult> fusions;  // their matrices and metrics are among `descriptors`
  RobustnessResult robustness;
  std::vector<PreprocessReport> preprocess;  // per model, what `preprocess:` changed (empty without it)
  // Groups of models whose files hold the same bytes (SHREC 2007 has two such pairs): they are at
  // distance 0 from each other and share their cached size functions.
  std::vector<std::vector<std::string>> identical_models;
  std::size_t cached = 0, computed = 0;                // size functions taken from / added to the cache
  std::size_t graphs_cached = 0, graphs_built = 0;     // skeletal graphs of the computed size functions
  std::size_t fields_cached = 0, fields_computed = 0;  // mapping functions f of those models
  std::map<std::string, double> stage_seconds;
  std::string out_dir;
};

}  // namespace sfx
