// Experiment files (YAML, schema v1; see configs/README.md): parsed and validated strictly into
// plain structs. Every error names the file and line:column. yaml-cpp stays in the .cpp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <sfx/params.hpp>
#include <sfx/plugin.hpp>
#include <sfx/retrieval/retrieval.hpp>

namespace sfx {

class PluginRegistry;
struct RegisteredPlugin;
struct Dataset;

struct SourceLocation {
  std::string file;
  int line = 0;             // 1-based; 0 = unknown
  int column = 0;           // 1-based
  std::string str() const;  // "file:line:column"
};

// A parameter as written in the file, before it is checked against the plugin's schema.
struct RawParam {
  std::string name;
  std::string text;          // scalar text
  bool is_scalar = true;     // false for a sequence or map (always a type error)
  bool is_null = false;      // written without a value (`k:` or `k: ~`; always an error)
  bool quoted = false;       // written as a quoted string
  SourceLocation where;      // of the value
  SourceLocation key_where;  // of the parameter's name
};

// A named plugin instance: `f3: {plugin: integral-geodesic, params: {samples: 64}}`.
struct PluginInstance {
  std::string id;  // the user's name for it
  PluginKind kind = PluginKind::mapping;
  std::string plugin;  // plugin name
  std::vector<RawParam> raw_params;
  SourceLocation where;
  // Filled by resolve_experiment():
  const RegisteredPlugin* resolved = nullptr;
  Params params;  // defaults + the file's values, checked against the schema
};

// One thing retrieval ranks by: a size-function descriptor (mapping, measuring, distance), a
// whole-mesh shape descriptor (a `shape_descriptors:` instance) or a fusion of others (`fusion:`).
struct Descriptor {
  std::string mapping, measuring, distance;  // instance ids of a size-function descriptor
  std::string shape;                         // or: the shape-descriptor instance id
  std::string fusion;                        // or: the fused descriptor's name
  std::string id() const {
    if (!fusion.empty()) return fusion;
    if (!shape.empty()) return shape;
    return mapping + "/" + measuring + "/" + distance;
  }
  bool is_size_function() const { return shape.empty() && fusion.empty(); }
  const char* kind() const { return !fusion.empty() ? "fusion" : !shape.empty() ? "shape" : "size-function"; }
};

struct DatasetConfig {
  std::string root;     // absolute
  std::string classes;  // absolute; CSV (file,class) or PSB .cla
  std::vector<std::string> include_classes, exclude_classes;
  std::size_t max_per_class = 0;  // 0 = all
  // Models of these classes enter as distractors (ranked, never queries), at most
  // distractors_per_class of each (0 = all): the paper's 20 unclassified manufactured models.
  std::vector<std::string> distractor_classes;
  std::size_t distractors_per_class = 0;
  std::size_t max_faces = 5'000'000;  // a larger mesh is refused before any work starts
  std::string generate;               // "synth": build the project's own dataset into root if missing
  std::size_t generate_per_class = 6;
  std::uint64_t generate_seed = 1;
  SourceLocation where;                      // of the dataset: section
  SourceLocation root_where, classes_where;  // of its root: and classes: values
};

struct SkeletonConfig {
  int levels = 15;
  std::vector<double> explicit_levels;
  bool refine = true;
  int max_refinement_rounds = 16;
  std::string canonical() const;  // part of cache keys
};

struct TrainingConfig {
  enum class Mode { none, models, per_class } mode = Mode::none;
  std::vector<std::string> models;  // model names (file stems / paths relative to root)
  std::size_t per_class = 0;
  std::uint64_t seed = 1;
};

struct SweepConfig {
  bool enabled = false;
  std::vector<std::string> mappings, measurings;  // instance ids ("all" expanded)
  std::vector<std::string> distances;             // the ranking is over mapping x measuring x distance
  std::vector<std::string> shapes;                // shape-descriptor instances ranked beside them
  TrainingConfig training;
  std::string criterion = "pr_area";
  std::size_t top_k = 5;
  SourceLocation where;
};

// A fused descriptor (paper §8.2, "how to automatically choose and combine the descriptors"):
// its members' matrices, each normalised, summed with weights, over the models every member has.
struct FusionConfig {
  std::string name;
  enum class Members { list, all, size_functions, top } members = Members::size_functions;
  std::vector<std::string> member_ids;  // Members::list: descriptor ids ('*' matches any text)
  std::size_t top = 0;                  // Members::top: the sweep's first `top`
  // rank: each row replaced by the ranks of its entries (ties share their mean rank), over n - 1,
  // then symmetrised; zscore: each row's finite entries standardised, then symmetrised; mean:
  // divided by the mean finite distance between training models (all models without a training set).
  enum class Normalize { rank, zscore, mean } normalize = Normalize::rank;
  enum class Weights { equal, learned } weights = Weights::equal;
  SourceLocation where;
};

struct EvaluationConfig {
  std::vector<std::size_t> recall_at;  // empty = 10, 20, ... up to the collection size
  TieRule ties = TieRule::expected;    // equal distances (sfx/retrieval/retrieval.hpp)
};

struct OutputConfig {
  std::string dir;  // absolute
  bool report = true;
  bool matrices = true;
  bool diagrams = true;
  // diagrams/<descriptor>/<model>.sfxd in this binary form (sfx/persistence/diagram_io.hpp): "exact"
  // (version 1), "compact" (version 2, binary32, within compact_single_error_bound) or "" (none).
  std::string binary_diagrams;
};

// What the descriptor cache keeps besides size functions (always kept). A skeletal graph of a
// 20k-face mesh takes ~0.4 MB and saves ~2 ms of rebuilding when only measuring functions change;
// a field takes 8 bytes per vertex and saves the mapping function (seconds for geodesic ones).
struct CacheConfig {
  bool skeletal_graphs = true;
  bool fields = true;
};

struct LimitsConfig {
  std::size_t max_models = 100000;
  std::size_t max_descriptors = 1000;
  std::size_t max_matrix_entries = 400'000'000;  // models² × descriptors
};

// One named step of a `preprocess:` or `degrade:` list, e.g. `- fill-holes: {max_hole_edges: 200}`.
struct StepConfig {
  std::string name;
  std::vector<RawParam> raw_params;
  SourceLocation where;
  // Filled by resolve_experiment():
  Params params;
  std::string canonical() const;  // "name{a=1;b=2}": part of cache keys
};
std::string canonical_steps(const std::vector<StepConfig>& steps);  // "" for no steps

// A degraded copy of the dataset (paper §7.2 / Table 1 robustness): each chosen model is damaged by
// `degrade`, repaired by `preprocess`, and retrieved as a query against the clean models.
struct VariantConfig {
  std::string name;
  std::vector<StepConfig> degrade, preprocess;
  SourceLocation where;
};

struct RobustnessConfig {
  std::vector<VariantConfig> variants;  // empty = no robustness check
  std::size_t per_class = 0;            // models per class that get variants; 0 = every query model
  std::uint64_t seed = 1;
  std::vector<std::string> descriptors;  // Descriptor::id()s evaluated; empty = all
  SourceLocation where;
};

struct Experiment {
  std::string path;  // the YAML file
  std::string name;
  std::vector<std::string> plugin_paths;  // absolute
  DatasetConfig dataset;
  SkeletonConfig skeleton;
  std::vector<PluginInstance> mappings, measurings, distances;
  std::vector<PluginInstance> shapes;   // shape-descriptor instances (`shape_descriptors:`)
  std::vector<Descriptor> descriptors;  // explicit + product expansions + sweep pairs + shapes, no duplicates
  SweepConfig sweep;
  std::vector<FusionConfig> fusions;
  EvaluationConfig evaluation;
  OutputConfig output;
  LimitsConfig limits;
  CacheConfig cache;
  std::vector<StepConfig> preprocess;  // applied to every model before validation, in order
  RobustnessConfig robustness;
  std::string source_text;  // the file as read, echoed into results

  const PluginInstance* mapping(const std::string& id) const;
  const PluginInstance* measuring(const std::string& id) const;
  const PluginInstance* distance(const std::string& id) const;
  const PluginInstance* shape(const std::string& id) const;
};

const char* to_string(FusionConfig::Normalize normalize);
const char* to_string(FusionConfig::Weights weights);

// Parses and validates the structure (keys, types, references between sections). Plugin names
// and parameters are checked by resolve_experiment(), which needs the registry.
Experiment parse_experiment(const std::string& path);
Experiment parse_experiment_text(const std::string& text, const std::string& path);

// Loads the experiment's plugin_paths into the registry (ConfigError for one that is not a folder).
void load_plugin_paths(const Experiment& experiment, PluginRegistry& registry);

// Loads plugin_paths into the registry, resolves plugin names and checks every parameter
// against its schema. Throws ConfigError naming file:line:column, plugin and parameter.
void resolve_experiment(Experiment& experiment, PluginRegistry& registry);

// The checks that need the dataset, made once it is loaded and before any model is: the limits
// (models, matrix entries), the sweep's training model names, and that its training and test sets
// each hold a class of two models. Throws ConfigError.
void check_experiment_dataset(const Experiment& experiment, const Dataset& dataset);

// Checks raw values against a schema (also used by CLI --param name=value).
Params resolve_params(const std::vector<ParamSpec>& schema, const std::vector<RawParam>& raw,
                      const std::string& plugin_name, const SourceLocation& where);
// The same with the subject of messages spelled out, e.g. "preprocess step 'fill-holes'".
Params resolve_params_of(const std::vector<ParamSpec>& schema, const std::vector<RawParam>& raw,
                         const std::string& subject, const SourceLocation& where);

// The command-line form of one preprocess step, `name` or `name:param=value,param=value`
// (`option` names the flag in messages). Checked against the step catalogue; throws ConfigError.
StepConfig parse_preprocess_option(const std::string& text, const std::string& option = "--preprocess");

}  // namespace sfx
