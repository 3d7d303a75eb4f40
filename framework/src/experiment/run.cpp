// The experiment executor. Every stage is a pure function of its inputs and parameters; the
// cache key of a size function is the mesh content hash plus every plugin name, version and
// parameter plus the skeleton settings it depends on, so a changed parameter recomputes exactly
// what depends on it.
#include <sfx/pipeline.hpp>

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <random>
#include <set>

#include <cstring>
#include <fstream>

#include <boost/filesystem.hpp>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <sfx/cache.hpp>
#include <sfx/degrade.hpp>
#include <sfx/diagram_io.hpp>
#include <sfx/graph_codec.hpp>
#include <sfx/mesh_context.hpp>
#include <sfx/mesh_io.hpp>
#include <sfx/persistence.hpp>
#include <sfx/preprocess.hpp>
#include <sfx/registry.hpp>
#include <sfx/skeleton.hpp>
#include <sfx/synth.hpp>
#include <sfx/text.hpp>

#include "outputs.hpp"
#include "progress.hpp"
#include "steps.hpp"

namespace sfx {

namespace fs = boost::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct StrictStop : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The code behind cached results: the content hash of the library holding sfx's own stages
// (libsfx, or the executable it is linked into), and of each plugin library. A rebuilt library
// keeps its name and version but not its bytes, so the old build's results are not reused.
std::string framework_code_hash() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<const void*>(&run_experiment), &info) == 0 || !info.dli_fname) return "unknown";
  try {
    return file_content_hash(info.dli_fname);
  } catch (const std::exception&) {
    return "unknown";
  }
}

std::string library_code_hash(const RegisteredPlugin& plugin) {
  if (plugin.library_path.empty() || plugin.library_path[0] == '<') return "static";  // linked in: the framework's hash covers it
  try {
    return file_content_hash(plugin.library_path);
  } catch (const std::exception&) {
    return "unknown:" + plugin.library_path;
  }
}

std::string plugin_key(const PluginInstance& inst, const std::string& code) {
  return inst.plugin + "@" + inst.resolved->descriptor.version + "{" + inst.params.canonical() + "}#" + code;
}

std::string encode_field(const ScalarField& f) {
  std::string out(f.values.size() * sizeof(double), '\0');
  if (!f.values.empty()) std::memcpy(out.data(), f.values.data(), out.size());
  return out;
}

std::optional<ScalarField> decode_field(const std::string& bytes, std::size_t vertices) {
  if (bytes.size() != vertices * sizeof(double)) return std::nullopt;
  ScalarField f;
  f.values.resize(vertices);
  if (vertices) std::memcpy(f.values.data(), bytes.data(), bytes.size());
  return f;
}

// A plugin's output is checked before anything downstream trusts it.
void check_values(const std::vector<double>& v, std::size_t expected, const std::string& what,
                  const std::string& unit) {
  if (v.size() != expected)
    throw PluginError(what + " returned " + std::to_string(v.size()) + " values for " + std::to_string(expected) + " " +
                      unit);
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw PluginError(what + " returned a non-finite value (" + std::to_string(v[i]) + ") at " +
                        (unit == "vertices" ? std::string("vertex") : unit.substr(0, unit.size() - 1)) +
                        " " + std::to_string(i));
}

struct Pair {
  std::size_t mapping, measuring;  // indices into the experiment's instance lists
};

// Calls a plugin; whatever it throws becomes a PluginError that names the plugin, so every
// failure line says which plugin failed on which model (a plugin's own message rarely does).
template <class F>
auto call_plugin(const char* kind, const std::string& plugin, F&& call) -> decltype(call()) {
  try {
    return call();
  } catch (const std::exception& e) {
    throw PluginError(std::string(kind) + " plugin '" + plugin + "' failed: " + e.what());
  } catch (...) {
    throw PluginError(std::string(kind) + " plugin '" + plugin + "' threw an exception that is not a std::exception");
  }
}

}  // namespace

double criterion_value(const RetrievalScores& s, const std::string& c) {
  if (c == "pr_area") return s.pr_area;
  if (c == "nn") return s.nn;
  if (c == "ft") return s.first_tier;
  if (c == "st") return s.second_tier;
  if (c == "e") return s.e_measure;
  if (c == "dcg") return s.dcg;
  if (c == "average_rank") return s.average_rank;
  if (c == "last_place") return s.last_place;
  throw ConfigError("unknown criterion '" + c + "'");
}

bool criterion_lower_is_better(const std::string& criterion) { return criterion == "average_rank"; }

bool criterion_better(double a, double b, const std::string& criterion) {
  return criterion_lower_is_better(criterion) ? a < b : a > b;
}

namespace {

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
    labels[a] = label < 0 ? label
                          : static_cast<int>(std::lower_bound(present.begin(), present.end(), label) - present.begin());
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

// Keeps `k` of a class's models drawn with `seed` (all if it has no more). Each class draws from
// its own generator, seeded by the seed and the class name, among its members sorted by name: the
// sample of one class depends neither on the order of the class file nor on the other classes
// (a class added, removed or lost to failures changes no other class's sample). Fisher-Yates with
// our own draws: std::shuffle's sequence is not specified across libraries.
void draw_per_class(std::vector<std::size_t>& members, const Dataset& ds, const std::string& class_name,
                    std::uint64_t seed, std::size_t k) {
  std::sort(members.begin(), members.end(),
            [&](std::size_t a, std::size_t b) { return ds.models[a].name < ds.models[b].name; });
  if (k >= members.size()) return;
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the class name
  for (unsigned char ch : class_name) h = (h ^ ch) * 1099511628211ull;
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(h), static_cast<std::uint32_t>(h >> 32)};
  std::mt19937_64 rng(sequence);
  for (std::size_t j = members.size(); j > 1; --j) std::swap(members[j - 1], members[rng() % j]);
  members.resize(k);
}

std::vector<std::size_t> pick_training(const SweepConfig& sweep, const Dataset& ds,
                                       const std::vector<std::size_t>& candidates) {
  std::vector<std::size_t> out;
  if (sweep.training.mode == TrainingConfig::Mode::models) {
    for (const auto& name : sweep.training.models) {
      auto it = std::find_if(candidates.begin(), candidates.end(), [&](std::size_t i) { return ds.models[i].name == name; });
      if (it == candidates.end())
        throw DataError("sweep.training.models: '" + name + "' failed (see above), so it cannot be a training model");
      if (ds.models[*it].label < 0)
        throw ConfigError(sweep.where.str() + ": sweep.training.models: '" + name +
                          "' is a distractor (it has no class), so it cannot be a training query; name labelled models");
      out.push_back(*it);
    }
  } else if (sweep.training.mode == TrainingConfig::Mode::per_class) {
    for (std::size_t c = 0; c < ds.class_names.size(); ++c) {
      std::vector<std::size_t> members;
      for (std::size_t i : candidates)
        if (ds.models[i].label == static_cast<int>(c)) members.push_back(i);
      draw_per_class(members, ds, ds.class_names[c], sweep.training.seed, sweep.training.per_class);
      out.insert(out.end(), members.begin(), members.end());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The models that get robustness variants: labelled models whose class has another member (so the
// variant is a scorable query), `per_class` of them per class drawn with the seed (0 = all).
std::vector<std::size_t> pick_variant_models(const RobustnessConfig& rob, const Dataset& ds) {
  std::vector<std::size_t> out;
  if (rob.variants.empty()) return out;
  for (std::size_t c = 0; c < ds.class_names.size(); ++c) {
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < ds.models.size(); ++i)
      if (ds.models[i].label == static_cast<int>(c)) members.push_back(i);
    if (members.size() < 2) continue;
    if (rob.per_class > 0) draw_per_class(members, ds, ds.class_names[c], rob.seed, rob.per_class);
    out.insert(out.end(), members.begin(), members.end());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string encode_report(const PreprocessReport& report) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& s : report.steps) j.push_back({{"step", s.step}, {"changes", s.changes}, {"notes", s.notes}});
  return j.dump();
}

std::optional<PreprocessReport> decode_report(const std::string& bytes) {
  const auto j = nlohmann::json::parse(bytes, nullptr, false);
  if (!j.is_array()) return std::nullopt;
  PreprocessReport report;
  try {
    for (const auto& s : j) {
      StepReport step;
      step.step = s.at("step").get<std::string>();
      step.changes = s.at("changes").get<std::map<std::string, double>>();
      step.notes = s.at("notes").get<std::vector<std::string>>();
      report.steps.push_back(std::move(step));
    }
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
  return report;
}

}  // namespace

RunResult run_experiment(const Experiment& ex, const PluginRegistry& registry, const RunOptions& requested) {
  (void)registry;  // instances were resolved against it; kept for symmetry with later stages
  if (requested.threads < 0)
    throw ConfigError("run: threads = " + std::to_string(requested.threads) + ", expected 0 (all cores) or a positive count");
  // TBB staffs no more threads than cores (warning about the rest) and its arena shutdown
  // crashed at -j 70000: more than the cores is taken as all of them.
  RunOptions options = requested;
  options.threads = std::min(options.threads, tbb::info::default_concurrency());
  const auto t_start = Clock::now();
  RunResult r;
  r.out_dir = options.out_dir.empty() ? ex.output.dir : options.out_dir;
  auto log = options.log ? options.log : [](const std::string& s) { std::cerr << s << "\n"; };
  auto info = [&](const std::string& s) {
    if (!options.quiet) log(s);
  };

  // ---- dataset (the project's own shapes are generated on first use, and again if the
  // generator settings change)
  auto t = Clock::now();
  if (ex.dataset.generate == "synth") {
    const std::string stamp = "synth per_class=" + std::to_string(ex.dataset.generate_per_class) +
                              " seed=" + std::to_string(ex.dataset.generate_seed) + " generator=" + SFX_VERSION_STRING;
    const fs::path stamp_file = fs::path(ex.dataset.root) / ".sfx-synth";
    std::string existing;
    if (std::ifstream in(stamp_file.string()); in) std::getline(in, existing);
    if (existing != stamp || !fs::exists(ex.dataset.classes)) {
      info("sfx: generating the built-in dataset into " + ex.dataset.root);
      SynthOptions so;
      so.per_class = ex.dataset.generate_per_class;
      so.seed = ex.dataset.generate_seed;
      generate_dataset(ex.dataset.root, so);
      detail::write_file_atomic(stamp_file.string(), stamp + "\n");
    }
  }
  r.dataset = load_dataset(ex.dataset);
  const Dataset& ds = r.dataset;
  const std::size_t n = ds.models.size();
  if (n > ex.limits.max_models)
    throw ConfigError(ex.path + ": the dataset has " + std::to_string(n) + " models, more than limits.max_models = " +
                      std::to_string(ex.limits.max_models));
  if (static_cast<double>(n) * n * ex.descriptors.size() > static_cast<double>(ex.limits.max_matrix_entries))
    throw ConfigError(ex.path + ": " + std::to_string(ex.descriptors.size()) + " descriptors over " + std::to_string(n) +
                      " models need " + std::to_string(static_cast<std::uint64_t>(n) * n * ex.descriptors.size()) +
                      " distance entries, more than limits.max_matrix_entries = " +
                      std::to_string(ex.limits.max_matrix_entries) + "; narrow the experiment or raise the limit");
  if (ex.sweep.enabled && ex.sweep.training.mode == TrainingConfig::Mode::models)
    for (const auto& name : ex.sweep.training.models)  // before any work: a typo is a config error
      if (std::none_of(ds.models.begin(), ds.models.end(), [&](const Model& m) { return m.name == name; })) {
        std::string examples;
        for (std::size_t i = 0; i < std::min<std::size_t>(3, n); ++i) examples += (i ? ", " : "") + ds.models[i].name;
        throw ConfigError(ex.sweep.where.str() + ": sweep.training.models: '" + name +
                          "' is not a model of the dataset; models are named as in the class file (e.g. " +
                          examples + ")");
      }
  if (ex.sweep.enabled && ex.sweep.training.mode != TrainingConfig::Mode::none) {
    // Before any work: a training or test set with no class of two models scores nothing, which
    // the sweep would only find out after computing every descriptor.
    std::vector<std::size_t> all(n);
    std::iota(all.begin(), all.end(), 0);
    const std::vector<std::size_t> training = pick_training(ex.sweep, ds, all);
    std::vector<std::size_t> test;
    std::set_difference(all.begin(), all.end(), training.begin(), training.end(), std::back_inserter(test));
    auto scorable = [&](const std::vector<std::size_t>& models) {
      std::map<int, std::size_t> members;
      for (std::size_t i : models)
        if (ds.models[i].label >= 0 && ++members[ds.models[i].label] == 2) return true;
      return false;
    };
    if (!scorable(training))
      throw ConfigError(ex.sweep.where.str() + ": sweep: the training set (" + std::to_string(training.size()) +
                        " models) has no class with two models, so no query can be scored; choose at least 2 "
                        "training models per class");
    if (!scorable(test))
      throw ConfigError(ex.sweep.where.str() + ": sweep: the test set (" + std::to_string(test.size()) +
                        " models left after training) has no class with two models; leave at least 2 models per "
                        "class outside the training set");
  }
  r.stage_seconds["dataset"] = seconds_since(t);
  info("sfx: " + std::to_string(n) + " models in " + std::to_string(ds.class_names.size()) + " classes, " +
       std::to_string(ex.descriptors.size()) + " descriptors");
  {
    // A class of one model (often a misspelt class name) is ranked but never scored as a query.
    std::vector<std::size_t> members(ds.class_names.size(), 0), example(ds.class_names.size(), 0);
    for (std::size_t i = 0; i < n; ++i)
      if (ds.models[i].label >= 0) {
        const auto c = static_cast<std::size_t>(ds.models[i].label);
        if (members[c]++ == 0) example[c] = i;
      }
    for (std::size_t c = 0; c < members.size(); ++c) {
      if (members[c] != 1) continue;
      std::vector<std::string> others;
      for (std::size_t k = 0; k < ds.class_names.size(); ++k)
        if (k != c && members[k] > 1) others.push_back(ds.class_names[k]);
      const auto close = closest_names(ds.class_names[c], others, 1);
      log("sfx: warning: class '" + ds.class_names[c] + "' has a single model (" + ds.models[example[c]].name +
          "): it is ranked but not scored as a query" +
          (close.empty() ? std::string() : "; did you mean '" + close.front() + "'?"));
    }
  }

  // ---- plugin objects (one per instance; stateless, shared by all threads)
  std::vector<std::unique_ptr<MappingFunction>> mappings;
  std::vector<std::unique_ptr<MeasuringFunction>> measurings;
  std::vector<std::unique_ptr<Distance>> distances;
  // A plugin's own check of its parameters (beyond the schema's ranges) is located at its entry.
  auto located = [](const PluginInstance& m, auto make) {
    try {
      return make();
    } catch (const ConfigError& e) {
      throw ConfigError(m.where.str() + ": " + m.id + " (plugin " + m.plugin + "): " + e.what());
    }
  };
  for (const auto& m : ex.mappings)
    mappings.push_back(located(m, [&] { return make_mapping(*m.resolved, m.params); }));
  for (const auto& m : ex.measurings)
    measurings.push_back(located(m, [&] { return make_measuring(*m.resolved, m.params); }));
  for (const auto& m : ex.distances)
    distances.push_back(located(m, [&] { return make_distance(*m.resolved, m.params); }));
  auto index_of = [](const std::vector<PluginInstance>& v, const std::string& id) {
    return static_cast<std::size_t>(std::find_if(v.begin(), v.end(), [&](const auto& p) { return p.id == id; }) - v.begin());
  };

  // The distinct (mapping, measuring) pairs behind the descriptors: size functions do not
  // depend on the distance.
  std::vector<Pair> pairs;
  std::vector<std::size_t> pair_of_descriptor;
  for (const auto& d : ex.descriptors) {
    Pair p{index_of(ex.mappings, d.mapping), index_of(ex.measurings, d.measuring)};
    auto it = std::find_if(pairs.begin(), pairs.end(), [&](const Pair& q) { return q.mapping == p.mapping && q.measuring == p.measuring; });
    if (it == pairs.end()) {
      pairs.push_back(p);
      it = pairs.end() - 1;
    }
    pair_of_descriptor.push_back(static_cast<std::size_t>(it - pairs.begin()));
  }
  // Cache keys of the plugin instances, with the code they run (see framework_code_hash).
  const std::string framework_code = framework_code_hash();
  std::map<std::string, std::string> library_hashes;
  auto instance_key = [&](const PluginInstance& inst) {
    auto it = library_hashes.find(inst.resolved->library_path);
    if (it == library_hashes.end())
      it = library_hashes.emplace(inst.resolved->library_path, library_code_hash(*inst.resolved)).first;
    return plugin_key(inst, framework_code + "/" + it->second);
  };
  std::vector<std::string> mapping_keys, measuring_keys;
  for (const auto& m : ex.mappings) mapping_keys.push_back(instance_key(m));
  for (const auto& m : ex.measurings) measuring_keys.push_back(instance_key(m));
  const std::string skeleton_key = ex.skeleton.canonical();
  SkeletonSettings settings;
  settings.levels = ex.skeleton.levels;
  settings.explicit_levels = ex.skeleton.explicit_levels;
  settings.refine = ex.skeleton.refine;
  settings.max_refinement_rounds = ex.skeleton.max_refinement_rounds;

  // ---- items: the dataset's models, then the robustness variants' damaged copies
  struct Item {
    std::size_t model;
    int variant;  // -1 = the model itself
  };
  std::vector<Item> items;
  for (std::size_t i = 0; i < n; ++i) items.push_back({i, -1});
  const auto& rob = ex.robustness;
  std::vector<std::size_t> variant_sources = pick_variant_models(rob, ds);
  for (std::size_t v = 0; v < rob.variants.size(); ++v)
    for (std::size_t q : variant_sources) items.push_back({q, static_cast<int>(v)});
  const std::size_t n_items = items.size();
  // Pairs the variants need: those of the robustness descriptors.
  std::vector<char> variant_pair(pairs.size(), 0), robustness_descriptor(ex.descriptors.size(), 0);
  for (std::size_t d = 0; d < ex.descriptors.size(); ++d)
    if (rob.descriptors.empty() ||
        std::count(rob.descriptors.begin(), rob.descriptors.end(), ex.descriptors[d].id())) {
      variant_pair[pair_of_descriptor[d]] = 1;
      robustness_descriptor[d] = 1;
    }
  auto item_name = [&](std::size_t it) {
    const Item& item = items[it];
    return ds.models[item.model].name + (item.variant < 0 ? "" : " [" + rob.variants[item.variant].name + "]");
  };
  const std::vector<PreprocessStep> pre_steps = detail::preprocess_steps_of(ex.preprocess);
  const std::string pre_canonical = canonical_steps(ex.preprocess);

  {
    boost::system::error_code ec;
    if (fs::exists(r.out_dir, ec) && !fs::is_directory(r.out_dir, ec))
      throw ConfigError(r.out_dir + ": the output folder is an existing file; choose another output.dir (or --out)");
    fs::create_directories(r.out_dir, ec);
    if (ec)
      throw Error(r.out_dir + ": cannot create the output folder (" + ec.message() +
                  "); choose a writable output.dir (or --out)");
  }
  if (const std::size_t stale = detail::remove_stale_temporaries(r.out_dir))
    info("sfx: removed " + std::to_string(stale) + " unfinished output file(s) of an interrupted run");
  std::unique_ptr<DescriptorCache> cache;
  std::atomic<bool> cache_write_failed{false};
  if (options.use_cache) cache = std::make_unique<DescriptorCache>((fs::path(r.out_dir) / "cache.sqlite").string(), log);

  // ---- per item: load (+ preprocess / degrade + repair), f per mapping, G^f once per mapping,
  // φ and size function per pair
  std::vector<std::vector<std::optional<SizeFunction>>> sf(n_items, std::vector<std::optional<SizeFunction>>(pairs.size()));
  std::vector<std::vector<nlohmann::json>> graph_info(n_items, std::vector<nlohmann::json>(ex.mappings.size()));
  std::vector<PreprocessReport> reports(n_items);
  std::vector<char> loaded_ok(n_items, 0);
  std::vector<std::string> content_hash(n_items);
  std::mutex failures_mutex;
  std::atomic<std::size_t> cached{0}, computed{0}, graphs_cached{0}, graphs_built{0}, fields_cached{0},
      fields_computed{0};
  std::atomic<bool> stop{false};
  auto fail = [&](std::size_t it, const std::string& stage, const std::string& what, const std::string& message,
                  const std::string& instance = "", const std::string& plugin = "", const std::string& mapping = "") {
    std::lock_guard<std::mutex> lock(failures_mutex);
    r.failures.push_back({item_name(it), stage, what, message, instance, plugin, mapping});
    log("sfx: model " + item_name(it) + " failed (" + stage + (what.empty() ? "" : ", " + what) + "): " + message);
    if (options.strict) stop = true;
  };

  t = Clock::now();
  {
    detail::Progress progress("descriptors", n_items, !options.quiet, log);
    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_items, 1), [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          if (stop) return;
          const Item item = items[i];
          const Model& model = ds.models[item.model];
          const VariantConfig* variant = item.variant < 0 ? nullptr : &rob.variants[static_cast<std::size_t>(item.variant)];
          std::string hash;
          try {
            if (!fs::exists(model.path)) throw MeshError(model.path + ": file not found");
            hash = file_content_hash(model.path);
            content_hash[i] = hash;
          } catch (const std::exception& e) {
            fail(i, "load", "", e.what());
            progress.tick();
            continue;
          }
          // Everything computed from a model depends on its content and on what was done to it.
          if (!pre_canonical.empty()) hash = cache_key({"preprocessed/1", hash, pre_canonical});
          if (variant)
            hash = cache_key({"variant/1", hash, canonical_steps(variant->degrade), canonical_steps(variant->preprocess)});
          const bool has_report = variant || !pre_canonical.empty();
          std::vector<std::string> keys(pairs.size());
          std::vector<std::string> graph_keys(ex.mappings.size());
          std::vector<char> needed(pairs.size(), 1);
          if (variant) needed = variant_pair;
          bool all_cached = cache != nullptr;
          std::vector<char> hit(pairs.size(), 0);
          for (std::size_t p = 0; p < pairs.size(); ++p) {
            if (!needed[p]) continue;
            const std::string& mapping_key = mapping_keys[pairs[p].mapping];
            keys[p] = cache_key({"size-function/1", hash, mapping_key, skeleton_key, measuring_keys[pairs[p].measuring]});
            graph_keys[pairs[p].mapping] = cache_key({"graph/1", hash, mapping_key, skeleton_key});
            if (cache) {
              if (auto bytes = cache->get("size-function", keys[p])) {
                try {
                  sf[i][p] = decode_size_function(*bytes);
                  hit[p] = 1;
                } catch (const Error&) {
                  sf[i][p].reset();  // unreadable entry: recompute it
                }
              }
              if (!sf[i][p]) all_cached = false;
            }
          }
          std::optional<PreprocessReport> cached_report;
          if (all_cached && has_report) {
            if (auto bytes = cache->get("preprocess", hash)) cached_report = decode_report(*bytes);
            if (!cached_report) all_cached = false;
          }
          // dataset.max_faces refuses a model whether or not its descriptors are cached: the
          // validated mesh's face count is cached with them (an older cache without it reloads).
          if (all_cached) {
            const auto faces = cache->get("mesh-faces", hash);
            std::size_t count = 0;
            if (!faces || std::from_chars(faces->data(), faces->data() + faces->size(), count).ec != std::errc()) {
              all_cached = false;
            } else {
              try {
                check_face_limit(model.path, count, ex.dataset.max_faces);
              } catch (const MeshError& e) {
                fail(i, variant ? "variant" : "load", variant ? variant->name : "", e.what(), variant ? variant->name : "");
                progress.tick();
                continue;
              }
            }
          }
          if (all_cached) {
            for (std::size_t m = 0; m < ex.mappings.size(); ++m)
              if (!graph_keys[m].empty())
                if (auto g = cache->get("graph", graph_keys[m])) graph_info[i][m] = nlohmann::json::parse(*g, nullptr, false);
            if (cached_report) reports[i] = std::move(*cached_report);
            loaded_ok[i] = 1;
            cached += static_cast<std::size_t>(std::count(hit.begin(), hit.end(), 1));
            progress.tick();
            continue;
          }
          TriangleMesh mesh;
          try {
            MeshLoadOptions lo;
            lo.max_faces = ex.dataset.max_faces;
            if (!variant) {
              // Also without steps: a validation error then names the preprocess step that would fix it.
              mesh = load_preprocessed(model.path, pre_steps, lo, &reports[i]);
            } else {
              const TriangleMesh clean = load_preprocessed(model.path, pre_steps, lo);
              PolygonSoup damaged = degrade(clean, detail::degrade_steps_of(variant->degrade));
              damaged.source = model.path + " [" + variant->name + "]";
              mesh = build_preprocessed(std::move(damaged), detail::preprocess_steps_of(variant->preprocess), lo, &reports[i]);
            }
          } catch (const std::bad_alloc&) {
            fail(i, variant ? "variant" : "load", variant ? variant->name : "",
                 model.path + ": out of memory while loading; the file (or its header counts) asks for more "
                 "than this machine has; simplify or split the mesh",
                 variant ? variant->name : "");
            progress.tick();
            continue;
          } catch (const std::exception& e) {
            fail(i, variant ? "variant" : "load", variant ? variant->name : "", e.what(), variant ? variant->name : "");
            progress.tick();
            continue;
          }
          loaded_ok[i] = 1;
          const LazyMeshContext context(mesh);  // per-mesh work shared by the plugins: the bounding box, the geodesic solver
          std::vector<std::pair<std::string, std::string>> new_entries, new_fields, new_graphs, new_skeletons;
          for (std::size_t m = 0; m < ex.mappings.size(); ++m) {
            std::vector<std::size_t> todo;
            for (std::size_t p = 0; p < pairs.size(); ++p)
              if (pairs[p].mapping == m && needed[p] && !sf[i][p]) todo.push_back(p);
            if (todo.empty()) continue;
            const auto& mi = ex.mappings[m];
            ScalarField f;
            try {
              const std::string fkey = cache_key({"field/1", hash, mapping_keys[m]});
              std::optional<ScalarField> hit;
              if (cache && ex.cache.fields)
                if (auto bytes = cache->get("field", fkey)) hit = decode_field(*bytes, mesh.vertex_count());
              if (hit) {
                f = std::move(*hit);
                ++fields_cached;
              } else {
                ++fields_computed;
                f = call_plugin("mapping", mi.plugin, [&] { return mappings[m]->evaluate_in(mesh, context); });
                check_values(f.values, mesh.vertex_count(), "mapping plugin '" + mi.plugin + "'", "vertices");
                if (cache && ex.cache.fields) new_fields.emplace_back(fkey, encode_field(f));
              }
            } catch (const std::exception& e) {
              fail(i, "mapping", mi.id, e.what(), mi.id, mi.plugin);
              continue;
            } catch (...) {  // a plugin may throw anything; it must not take the run down
              fail(i, "mapping", mi.id, "mapping plugin '" + mi.plugin + "' threw an exception that is not a std::exception",
                   mi.id, mi.plugin);
              continue;
            }
            SkeletalGraph graph;
            bool graph_hit = false;
            const bool keep_graphs = cache && ex.cache.skeletal_graphs;
            if (keep_graphs)
              if (auto bytes = cache->get("skeletal-graph", graph_keys[m])) {
                try {
                  graph = decode_skeletal_graph(*bytes, mesh.vertex_count());
                  graph_hit = true;
                  ++graphs_cached;
                } catch (const Error&) {
                  graph = SkeletalGraph{};  // unreadable entry: rebuild it
                }
              }
            if (!graph_hit) {
              try {
                graph = build_skeletal_graph(mesh, f, settings);
                ++graphs_built;
              } catch (const std::exception& e) {
                fail(i, "skeleton", mi.id, e.what(), "", "", mi.id);
                continue;
              }
              if (keep_graphs) {
                try {
                  new_skeletons.emplace_back(graph_keys[m], encode_skeletal_graph(graph));
                } catch (const Error& e) {  // not storable (e.g. over 2^32 elements): rebuild next time
                  log("sfx: warning: " + item_name(i) + ": skeletal graph of '" + mi.id + "' not cached: " + e.what());
                }
              }
            }
            nlohmann::json gi = {{"nodes", graph.node_count()},
                                 {"arcs", graph.arc_count()},
                                 {"cycles", independent_cycles(graph)},
                                 {"refinement_rounds", graph.refinement_rounds},
                                 {"warnings", graph.warnings}};
            graph_info[i][m] = gi;
            if (cache) new_graphs.emplace_back(graph_keys[m], gi.dump());
            for (std::size_t p : todo) {
              const auto& si = ex.measurings[pairs[p].measuring];
              try {
                auto phi = call_plugin("measuring", si.plugin, [&] {
                  return measurings[pairs[p].measuring]->evaluate({mesh, f, graph, &context});
                });
                check_values(phi, graph.node_count(), "measuring plugin '" + si.plugin + "'", "nodes");
                sf[i][p] = size_function(graph, phi);
                if (cache) new_entries.emplace_back(keys[p], encode_size_function(*sf[i][p]));
                ++computed;
              } catch (const std::exception& e) {
                fail(i, "measuring", si.id + " on " + mi.id, e.what(), si.id, si.plugin, mi.id);
              } catch (...) {
                fail(i, "measuring", si.id + " on " + mi.id,
                     "measuring plugin '" + si.plugin + "' threw an exception that is not a std::exception", si.id,
                     si.plugin, mi.id);
              }
            }
          }
          if (cache && !cache_write_failed.load()) {
            // Size functions last: an entry present implies its graph summary (and the model's
            // preprocessing report) was written too.
            try {
              if (has_report) cache->put("preprocess", hash, encode_report(reports[i]));
              cache->put("mesh-faces", hash, std::to_string(mesh.face_count()));
              if (!new_fields.empty()) cache->put_many("field", new_fields);
              if (!new_graphs.empty()) cache->put_many("graph", new_graphs);
              if (!new_skeletons.empty()) cache->put_many("skeletal-graph", new_skeletons);
              if (!new_entries.empty()) cache->put_many("size-function", new_entries);
            } catch (const DataError& e) {
              // A damaged file or a full disk costs the cache, not the run: results are computed anyway.
              if (!cache_write_failed.exchange(true))
                log(std::string("sfx: warning: ") + e.what() + "; this run goes on without storing in the cache");
            }
          }
          cached += static_cast<std::size_t>(std::count(hit.begin(), hit.end(), 1));
          progress.tick();
        }
      });
    });
  }
  r.stage_seconds["descriptors"] = seconds_since(t);
  r.preprocess.assign(reports.begin(), reports.begin() + static_cast<std::ptrdiff_t>(n));
  r.cached = cached;
  r.computed = computed;
  r.graphs_cached = graphs_cached;
  r.graphs_built = graphs_built;
  r.fields_cached = fields_cached;
  r.fields_computed = fields_computed;
  // Failures in a deterministic order, whatever the thread schedule.
  std::sort(r.failures.begin(), r.failures.end(), [&](const ModelFailure& a, const ModelFailure& b) {
    return std::tie(a.model, a.stage, a.what) < std::tie(b.model, b.stage, b.what);
  });
  if (options.strict && !r.failures.empty()) {
    r.exit_code = 1;
    return r;
  }
  {
    // Identical files are legal (a benchmark may hold duplicates) but surprising: they find each
    // other at distance 0, and on a cold run the second one's size functions come from the cache.
    std::map<std::string, std::vector<std::string>> by_hash;
    for (std::size_t i = 0; i < n; ++i)
      if (!content_hash[i].empty()) by_hash[content_hash[i]].push_back(ds.models[i].name);
    for (auto& [h, names] : by_hash)
      if (names.size() > 1) {
        std::sort(names.begin(), names.end());
        r.identical_models.push_back(names);
      }
    std::sort(r.identical_models.begin(), r.identical_models.end());
    for (const auto& names : r.identical_models) {
      std::string list;
      for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
      log("sfx: warning: " + std::to_string(names.size()) + " models have identical files (" + list +
          "): they are at distance 0 from each other, and their size functions are computed once (so a cold "
          "run counts some as cached); remove the copies unless the collection means to hold them");
    }
  }
  info("sfx: size functions: " + std::to_string(r.cached) + " cached, " + std::to_string(r.computed) +
       " computed; skeletal graphs: " + std::to_string(r.graphs_cached) + " cached, " + std::to_string(r.graphs_built) +
       " built; mapping fields: " + std::to_string(r.fields_cached) + " cached, " + std::to_string(r.fields_computed) +
       " computed");

  // ---- distance matrices and evaluation, per descriptor
  if (n > 0 && std::none_of(loaded_ok.begin(), loaded_ok.begin() + static_cast<std::ptrdiff_t>(n), [](char ok) { return ok != 0; }))
    throw DataError("every one of the " + std::to_string(n) + " models failed to load (each is listed above); "
                    "nothing is left to compare: fix the meshes, or the dataset and preprocess settings");
  std::vector<int> all_labels(n);
  for (std::size_t i = 0; i < n; ++i) all_labels[i] = ds.models[i].label;
  const auto loaded_models = static_cast<std::size_t>(
      std::count_if(loaded_ok.begin(), loaded_ok.begin() + static_cast<std::ptrdiff_t>(n), [](char ok) { return ok != 0; }));
  t = Clock::now();
  double eval_seconds = 0;
  for (std::size_t d = 0; d < ex.descriptors.size(); ++d) {
    DescriptorResult res;
    res.descriptor = ex.descriptors[d];
    const std::size_t p = pair_of_descriptor[d];
    for (std::size_t i = 0; i < n; ++i)
      if (sf[i][p]) {
        res.models.push_back(i);
        res.size_functions.push_back(*sf[i][p]);
      }
    const Distance& dist = *distances[index_of(ex.distances, res.descriptor.distance)];
    // A distance is checked like every plugin output: NaN or a negative value would silently
    // corrupt every ranking, so the run stops with the plugin and the descriptor named.
    const std::string& dist_plugin = ex.distance(res.descriptor.distance)->plugin;
    try {
      res.matrix = distance_matrix(res.size_functions, [&](const SizeFunction& a, const SizeFunction& b) {
        const double v = call_plugin("distance", dist_plugin, [&] { return dist.evaluate(a, b); });
        if (std::isnan(v) || v < 0)
          throw PluginError("distance plugin '" + dist_plugin + "' returned " + std::to_string(v) +
                            "; a distance must be >= 0 or +inf (incomparable)");
        return v;
      }, options.threads);
    } catch (const std::exception& e) {
      throw PluginError("descriptor " + res.descriptor.id() + ": " + e.what());
    }
    const auto te = Clock::now();
    std::vector<std::size_t> local(res.models.size());
    std::iota(local.begin(), local.end(), 0);
    std::vector<int> labels(res.models.size());
    for (std::size_t k = 0; k < res.models.size(); ++k) labels[k] = all_labels[res.models[k]];
    try {
      res.metrics = evaluate_subset(res.matrix, labels, local, ex.evaluation);
    } catch (const DataError& e) {
      // With every loaded model the collection itself cannot be scored (the labels): stop.
      if (res.models.size() == loaded_models) throw;
      // One descriptor whose plugin failed on (nearly) every model costs that descriptor only.
      res.evaluated = false;
      const std::string reason = "only " + std::to_string(res.models.size()) + " of the " + std::to_string(n) +
                                 " models have its size function (its failures are listed above), too few to "
                                 "score any query";
      r.skipped.push_back({res.descriptor.id(), res.models.size(), reason, e.what()});
      log("sfx: warning: descriptor " + res.descriptor.id() + " is left out of the results: " + reason);
    }
    eval_seconds += seconds_since(te);
    r.descriptors.push_back(std::move(res));
  }
  if (!r.skipped.empty() && r.skipped.size() == r.descriptors.size()) {
    // Every descriptor failed on every model (e.g. explicit skeleton levels outside every f):
    // the failures say why, the retrieval error would only say that nothing was left.
    const bool none_computed = std::all_of(r.skipped.begin(), r.skipped.end(), [](const SkippedDescriptor& s) { return s.models == 0; });
    if (none_computed && !r.failures.empty())
      throw DataError("every descriptor failed on every model (" + std::to_string(r.failures.size()) +
                      " failures, listed above; the first: " + r.failures.front().model + " (" +
                      r.failures.front().stage + "): " + r.failures.front().message + "); nothing is left to compare");
    throw DataError(r.skipped.front().retrieval_error);  // no descriptor at all: the dataset is the problem
  }
  r.stage_seconds["distances"] = seconds_since(t) - eval_seconds;
  r.stage_seconds["evaluation"] = eval_seconds;

  // ---- sweep (paper §7.4): rank pairs on the training set, evaluate on the test set
  t = Clock::now();
  if (ex.sweep.enabled) {
    SweepResult& sw = r.sweep;
    sw.enabled = true;
    sw.criterion = ex.sweep.criterion;
    std::vector<std::size_t> sweep_descriptors;
    for (std::size_t d = 0; d < ex.descriptors.size(); ++d) {
      const auto& de = ex.descriptors[d];
      if (de.distance == ex.sweep.distance &&
          std::count(ex.sweep.mappings.begin(), ex.sweep.mappings.end(), de.mapping) &&
          std::count(ex.sweep.measurings.begin(), ex.sweep.measurings.end(), de.measuring) &&
          r.descriptors[d].evaluated)
        sweep_descriptors.push_back(d);
    }
    if (sweep_descriptors.empty())
      throw DataError("sweep: every descriptor of the sweep was left out (see above); nothing is left to rank");
    // Models every sweep descriptor has (a model that failed anywhere drops out of the sweep).
    std::vector<std::size_t> common;
    for (std::size_t i = 0; i < n; ++i) {
      bool everywhere = true;
      for (std::size_t d : sweep_descriptors) everywhere &= static_cast<bool>(sf[i][pair_of_descriptor[d]]);
      if (everywhere) common.push_back(i);
    }
    sw.training_models = pick_training(ex.sweep, ds, common);
    if (sw.training_models.empty()) {
      sw.training_models = common;  // no training set given: rank on everything (stated in the report)
      sw.test_models = common;
      sw.held_out = false;
    } else {
      std::set_difference(common.begin(), common.end(), sw.training_models.begin(), sw.training_models.end(),
                          std::back_inserter(sw.test_models));
    }
    // Sub-matrices are indexed in each descriptor's own model list; `common` ⊆ each list.
    auto positions = [&](const DescriptorResult& res, const std::vector<std::size_t>& models) {
      std::vector<std::size_t> pos;
      for (std::size_t m : models)
        pos.push_back(static_cast<std::size_t>(std::lower_bound(res.models.begin(), res.models.end(), m) - res.models.begin()));
      return pos;
    };
    auto result_of = [&](const std::string& id) -> const DescriptorResult& {
      return *std::find_if(r.descriptors.begin(), r.descriptors.end(),
                           [&](const DescriptorResult& res) { return res.descriptor.id() == id; });
    };
    auto labels_of = [&](const DescriptorResult& res) {
      std::vector<int> labels(res.models.size());
      for (std::size_t k = 0; k < res.models.size(); ++k) labels[k] = all_labels[res.models[k]];
      return labels;
    };
    for (std::size_t d : sweep_descriptors) {
      const auto& res = r.descriptors[d];
      SweepEntry e;
      e.descriptor = res.descriptor.id();
      try {
        e.training = evaluate_subset(res.matrix, labels_of(res), positions(res, sw.training_models), ex.evaluation);
      } catch (const DataError& err) {
        throw ConfigError(ex.path + ": sweep: the training set (" + std::to_string(sw.training_models.size()) +
                          " models) cannot be scored: " + err.what() + "; choose at least 2 training models per class");
      }
      e.training_score = criterion_value(e.training, sw.criterion);
      sw.ranking.push_back(std::move(e));
    }
    std::stable_sort(sw.ranking.begin(), sw.ranking.end(), [&](const SweepEntry& a, const SweepEntry& b) {
      return criterion_better(a.training_score, b.training_score, sw.criterion);
    });
    for (std::size_t j = 1; j < sw.ranking.size() && sw.ranking[j].training_score == sw.ranking[0].training_score; ++j)
      ++sw.selection_ties;
    // Only the top_k are scored on the test set: the rest of the ranking is training evidence.
    for (std::size_t j = 0; j < sw.ranking.size(); ++j) {
      SweepEntry& e = sw.ranking[j];
      e.tested = j < ex.sweep.top_k;
      if (!e.tested) continue;
      const DescriptorResult& res = result_of(e.descriptor);
      try {
        e.test = evaluate_subset(res.matrix, labels_of(res), positions(res, sw.test_models), ex.evaluation);
      } catch (const DataError& err) {
        throw ConfigError(ex.path + ": sweep: the test set (" + std::to_string(sw.test_models.size()) +
                          " models left after training) cannot be scored: " + err.what() +
                          "; leave at least 2 models per class outside the training set");
      }
    }

    // combine (beyond the paper, its §8.2): the top-k descriptors' distances, each divided by its
    // mean finite training distance, mixed with weights chosen on the training set.
    const std::size_t k = std::min(ex.sweep.combine_top_k, sw.ranking.size());
    if (ex.sweep.combine_top_k >= 2 && k < 2)
      log("sfx: warning: sweep.combine asks for the top " + std::to_string(ex.sweep.combine_top_k) +
          " descriptors, but the sweep ranks only " + std::to_string(k) + "; no combined descriptor is made");
    if (k >= 2) {
      std::vector<const DescriptorResult*> parts;
      for (std::size_t j = 0; j < k; ++j) {
        sw.combined_of.push_back(sw.ranking[j].descriptor);
        parts.push_back(&result_of(sw.ranking[j].descriptor));
      }
      const std::size_t c = common.size();
      std::vector<std::vector<double>> normalized(k, std::vector<double>(c * c));
      for (std::size_t j = 0; j < k; ++j) {
        const auto pos = positions(*parts[j], common);
        const auto tpos = positions(*parts[j], sw.training_models);
        double sum = 0;
        std::size_t cnt = 0;
        for (std::size_t a : tpos)
          for (std::size_t b : tpos)
            if (a != b && std::isfinite(parts[j]->matrix(a, b))) sum += parts[j]->matrix(a, b), ++cnt;
        const double scale = (cnt && sum > 0) ? sum / cnt : 1.0;
        for (std::size_t a = 0; a < c; ++a)
          for (std::size_t b = 0; b < c; ++b) normalized[j][a * c + b] = parts[j]->matrix(pos[a], pos[b]) / scale;
      }
      std::vector<int> common_labels(c);
      for (std::size_t a = 0; a < c; ++a) common_labels[a] = all_labels[common[a]];
      std::vector<std::size_t> train_pos, test_pos;
      for (std::size_t a = 0; a < c; ++a) {
        if (std::binary_search(sw.training_models.begin(), sw.training_models.end(), common[a])) train_pos.push_back(a);
        if (std::binary_search(sw.test_models.begin(), sw.test_models.end(), common[a])) test_pos.push_back(a);
      }
      auto mix = [&](const std::vector<double>& w) {
        DistanceMatrix m;
        m.count = c;
        m.values.assign(c * c, 0.0);
        for (std::size_t j = 0; j < k; ++j)
          if (w[j] > 0)
            for (std::size_t e = 0; e < c * c; ++e) m.values[e] += w[j] * normalized[j][e];
        return m;
      };
      // Weights on the simplex in steps of 1/10 (k ≤ 4), else proportional to the training score.
      std::vector<double> best_w(k, 1.0 / k);
      if (k <= 4) {
        double best = -INFINITY;
        std::vector<int> q(k, 0);
        std::function<void(std::size_t, int)> search = [&](std::size_t j, int left) {
          if (j + 1 == k) {
            q[j] = left;
            std::vector<double> w(k);
            for (std::size_t x = 0; x < k; ++x) w[x] = q[x] / 10.0;
            // Oriented so that higher is better; a new best must win by more than rounding.
            const double value = criterion_value(evaluate_subset(mix(w), common_labels, train_pos, ex.evaluation), sw.criterion);
            const double s = criterion_lower_is_better(sw.criterion) ? -value : value;
            if (s > best + 1e-12) best = s, best_w = w;
            return;
          }
          for (int v = left; v >= 0; --v) {
            q[j] = v;
            search(j + 1, left - v);
          }
        };
        search(0, 10);
      } else {
        // Proportional to the training score (to its inverse when lower is better).
        auto merit = [&](std::size_t j) {
          const double v = sw.ranking[j].training_score;
          return std::max(1e-9, criterion_lower_is_better(sw.criterion) ? 1.0 / std::max(v, 1e-9) : v);
        };
        double total = 0;
        for (std::size_t j = 0; j < k; ++j) total += merit(j);
        for (std::size_t j = 0; j < k; ++j) best_w[j] = merit(j) / total;
      }
      sw.combined_weights = best_w;
      sw.combined_matrix = mix(best_w);
      sw.combined_test = evaluate_subset(sw.combined_matrix, common_labels, test_pos, ex.evaluation);
      sw.combined_training = evaluate_subset(sw.combined_matrix, common_labels, train_pos, ex.evaluation);
    }
  }
  r.stage_seconds["sweep"] = seconds_since(t);

  // ---- robustness (paper §7.2, Table 1): each variant copy queries the clean collection in place
  // of its original, so its relevant items and class size are the original's in the clean run
  t = Clock::now();
  if (!rob.variants.empty()) {
    RobustnessResult& rr = r.robustness;
    rr.enabled = true;
    for (const auto& v : rob.variants) rr.variants.push_back(v.name);
    rr.variant_models.resize(rob.variants.size());
    for (std::size_t it = n; it < n_items; ++it) {
      RobustnessVariantModel vm;
      vm.model = items[it].model;
      vm.ok = loaded_ok[it] != 0;
      vm.repair = reports[it];
      rr.variant_models[static_cast<std::size_t>(items[it].variant)].push_back(std::move(vm));
    }
    std::vector<std::size_t> rob_descriptors;
    for (std::size_t d = 0; d < ex.descriptors.size(); ++d)
      // The descriptors named, not every descriptor sharing their (mapping, measuring) pair.
      if (robustness_descriptor[d] && r.descriptors[d].evaluated) rob_descriptors.push_back(d);
    std::vector<RobustnessEntry> entries(rob.variants.size() * rob_descriptors.size());
    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, entries.size(), [&](std::size_t e) {
        const std::size_t v = e / rob_descriptors.size();
        const std::size_t d = rob_descriptors[e % rob_descriptors.size()];
        const DescriptorResult& res = r.descriptors[d];
        const std::size_t p = pair_of_descriptor[d];
        const Distance& dist = *distances[index_of(ex.distances, res.descriptor.distance)];
        RobustnessEntry& entry = entries[e];
        entry.variant = rob.variants[v].name;
        entry.descriptor = res.descriptor.id();
        const std::size_t m = res.models.size();
        std::vector<double> work(res.matrix.values);  // row q is replaced by the variant's row, then restored
        RetrievalInput in;
        in.n = m;
        in.distances = work.data();
        in.labels.resize(m);
        for (std::size_t k = 0; k < m; ++k) in.labels[k] = all_labels[res.models[k]];
        in.ties = ex.evaluation.ties;
        std::vector<QueryMetrics> degraded, clean;
        double identified = 0, closer = 0, rank_sum = 0;
        for (std::size_t it = n; it < n_items; ++it) {
          if (items[it].variant != static_cast<int>(v) || !sf[it][p]) continue;
          const auto pos = std::lower_bound(res.models.begin(), res.models.end(), items[it].model);
          if (pos == res.models.end() || *pos != items[it].model) continue;  // the original failed
          const std::size_t q = static_cast<std::size_t>(pos - res.models.begin());
          RobustnessModel rm;
          rm.model = items[it].model;
          rm.nearest_same = rm.nearest_other = INFINITY;
          for (std::size_t j = 0; j < m; ++j) {
            if (j == q) continue;
            const double dq = res.matrix(q, j);
            if (in.labels[j] == in.labels[q]) rm.nearest_same = std::min(rm.nearest_same, dq);
            else rm.nearest_other = std::min(rm.nearest_other, dq);
          }
          try {
            clean.push_back(evaluate_query(in, q, ex.evaluation.recall_at));
          } catch (const DataError&) {
            continue;  // the rest of its class failed: nothing relevant to retrieve
          }
          std::vector<double> row(m);
          for (std::size_t j = 0; j < m; ++j) row[j] = dist.evaluate(*sf[it][p], res.size_functions[j]);
          rm.to_original = row[q];
          // The original's rank among every clean model, ties as in the evaluation: by index, or
          // the expectation over the orders of the models as far from the copy as the original.
          std::size_t closer_models = 0, tied = 0;
          for (std::size_t j = 0; j < m; ++j)
            if (j != q) {
              closer_models += row[j] < row[q] || (ex.evaluation.ties == TieRule::index && row[j] == row[q] && j < q);
              tied += ex.evaluation.ties == TieRule::expected && row[j] == row[q];
            }
          rm.original_rank = 1 + static_cast<double>(closer_models) + 0.5 * static_cast<double>(tied);
          const double first = closer_models == 0 ? 1.0 / static_cast<double>(tied + 1) : 0.0;
          std::copy(row.begin(), row.end(), work.begin() + static_cast<std::ptrdiff_t>(q * m));
          degraded.push_back(evaluate_query(in, q, ex.evaluation.recall_at));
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
          entry.degraded = average_queries(degraded, ex.evaluation.recall_at);
          entry.clean = average_queries(clean, ex.evaluation.recall_at);
          entry.identified = identified / k;
          entry.closer_than_class = closer / k;
          entry.mean_original_rank = rank_sum / k;
        }
      });
    });
    rr.entries = std::move(entries);
  }
  r.stage_seconds["robustness"] = seconds_since(t);

  // ---- outputs
  t = Clock::now();
  r.descriptors.erase(std::remove_if(r.descriptors.begin(), r.descriptors.end(),
                                     [](const DescriptorResult& d) { return !d.evaluated; }),
                      r.descriptors.end());
  r.exit_code = r.failures.empty() && r.skipped.empty() ? 0 : 3;
  r.stage_seconds["total"] = seconds_since(t_start);
  if (const std::size_t removed = detail::write_outputs(ex, r, graph_info, options.threads))
    info("sfx: removed " + std::to_string(removed) + " output file(s) of an earlier run that this run does not produce");
  r.stage_seconds["outputs"] = seconds_since(t);
  info("sfx: results in " + r.out_dir);
  return r;
}

}  // namespace sfx
