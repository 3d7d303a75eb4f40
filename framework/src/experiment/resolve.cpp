// Resolution of a parsed experiment: plugin names against the registry, every parameter against
// its plugin's schema, preprocess and degrade steps against their catalogues, and (once the
// dataset is known) the checks that need the models. Every error names file:line:column.
#include <sfx/experiment/experiment.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>
#include <map>

#include <boost/filesystem.hpp>

#include <sfx/core/registry.hpp>
#include <sfx/core/text.hpp>
#include <sfx/experiment/dataset.hpp>

#include "sampling.hpp"
#include "steps.hpp"
#include "yaml_bool.hpp"

namespace sfx {

namespace fs = boost::filesystem;
using detail::parse_yaml_bool;

Params resolve_params(const std::vector<ParamSpec>& schema, const std::vector<RawParam>& raw,
                      const std::string& plugin_name, const SourceLocation& where) {
  return resolve_params_of(schema, raw, "plugin '" + plugin_name + "'", where);
}

Params resolve_params_of(const std::vector<ParamSpec>& schema, const std::vector<RawParam>& raw,
                         const std::string& subject, const SourceLocation& where) {
  Params params = default_params(schema);
  std::vector<std::string> declared;
  for (const auto& s : schema) declared.push_back(s.name);
  for (std::size_t k = 0; k < raw.size(); ++k) {
    const RawParam& rp = raw[k];
    auto it = std::find_if(schema.begin(), schema.end(), [&](const ParamSpec& s) { return s.name == rp.name; });
    const std::string here = (rp.where.line ? rp.where : where).str() + ": " + subject;
    // YAML refuses a repeated key itself; command lines (--param, --step k=v,...) come here.
    for (std::size_t j = 0; j < k; ++j)
      if (raw[j].name == rp.name)
        throw ConfigError((rp.key_where.line ? rp.key_where : where).str() + ": " + subject + ": parameter '" +
                          rp.name + "' is given twice ('" + raw[j].text + "', then '" + rp.text + "'); give it once");
    if (it == schema.end()) {
      std::string msg =
          (rp.key_where.line ? rp.key_where : where).str() + ": " + subject + " has no parameter '" + rp.name + "'";
      msg += did_you_mean(rp.name, declared);
      msg +=
          declared.empty() ? " (it takes no parameters)" : " (parameters: " + join_alternatives(declared, ", ") + ")";
      throw ConfigError(msg);
    }
    const ParamSpec& spec = *it;
    const std::string what = here + ", parameter '" + spec.name + "': expected " + to_string(spec.type);
    if (rp.is_null)
      throw ConfigError(what + ", found nothing (null); give a value, or leave the parameter out for its default");
    if (!rp.is_scalar) throw ConfigError(what + ", found a list or mapping");
    const std::string& s = rp.text;
    auto range_check = [&](double v) {
      if ((spec.min && v < *spec.min) || (spec.max && v > *spec.max)) {
        throw ConfigError(here + ", parameter '" + spec.name + "': expected a value in " + format_param_range(spec) +
                          ", found " + s);
      }
    };
    switch (spec.type) {
      case ParamType::integer: {
        std::int64_t v = 0;
        auto res = std::from_chars(s.data(), s.data() + s.size(), v);
        if (!rp.quoted && res.ec == std::errc::result_out_of_range && res.ptr == s.data() + s.size())
          range_check(s[0] == '-' ? -HUGE_VAL : HUGE_VAL);  // an integer beyond 64 bits: out of every range
        if (rp.quoted || res.ec != std::errc() || res.ptr != s.data() + s.size())
          throw ConfigError(what + ", found '" + s + "'");
        range_check(static_cast<double>(v));
        params.set(spec.name, v);
        break;
      }
      case ParamType::real: {
        double v = 0;
        auto res = std::from_chars(s.data(), s.data() + s.size(), v);
        if (rp.quoted || res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(v))
          throw ConfigError(what + " (a finite number), found '" + s + "'");
        range_check(v);
        params.set(spec.name, v);
        break;
      }
      case ParamType::boolean: {
        bool value = false;
        if (!rp.quoted && parse_yaml_bool(s, value))
          params.set(spec.name, value);
        else
          throw ConfigError(what + " (true or false), found '" + s + "'");
        break;
      }
      case ParamType::string:
        params.set(spec.name, s);
        break;
      case ParamType::choice: {
        if (std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end()) {
          std::string msg = here + ", parameter '" + spec.name + "': expected one of " +
                            join_alternatives(spec.choices) + ", found '" + s + "'";
          msg += did_you_mean(s, spec.choices);
          throw ConfigError(msg);
        }
        params.set(spec.name, s);
        break;
      }
    }
  }
  return params;
}

void load_plugin_paths(const Experiment& ex, PluginRegistry& registry) {
  for (const auto& dir : ex.plugin_paths) {
    if (!fs::is_directory(dir)) throw ConfigError(ex.path + ": plugin_paths entry '" + dir + "' is not a folder");
    registry.load_directory(dir);
  }
}

void resolve_experiment(Experiment& ex, PluginRegistry& registry) {
  load_plugin_paths(ex, registry);
  for (auto* pool : {&ex.mappings, &ex.measurings, &ex.distances, &ex.shapes}) {
    for (auto& inst : *pool) {
      try {
        inst.resolved = &registry.get(inst.kind, inst.plugin);
      } catch (const ConfigError& e) {
        throw ConfigError(inst.where.str() + ": " + e.what());
      }
      inst.params = resolve_params(inst.resolved->descriptor.params, inst.raw_params, inst.plugin, inst.where);
    }
  }
  detail::resolve_steps(ex.preprocess, detail::StepKind::preprocess);
  for (auto& v : ex.robustness.variants) {
    detail::resolve_steps(v.degrade, detail::StepKind::degrade);
    detail::resolve_steps(v.preprocess, detail::StepKind::preprocess);
  }
}

namespace {

void check_limits(const Experiment& ex, const Dataset& ds) {
  const std::size_t n = ds.models.size();
  if (n > ex.limits.max_models)
    throw ConfigError(ex.path + ": the dataset has " + std::to_string(n) +
                      " models, more than limits.max_models = " + std::to_string(ex.limits.max_models));
  if (static_cast<double>(n) * n * ex.descriptors.size() > static_cast<double>(ex.limits.max_matrix_entries))
    throw ConfigError(
        ex.path + ": " + std::to_string(ex.descriptors.size()) + " descriptors over " + std::to_string(n) +
        " models need " + std::to_string(static_cast<std::uint64_t>(n) * n * ex.descriptors.size()) +
        " distance entries, more than limits.max_matrix_entries = " + std::to_string(ex.limits.max_matrix_entries) +
        "; narrow the experiment or raise the limit");
}

// Before any work: a typo in a training model's name is a configuration error.
void check_training_names(const Experiment& ex, const Dataset& ds) {
  if (!ex.sweep.enabled || ex.sweep.training.mode != TrainingConfig::Mode::models) return;
  for (const auto& name : ex.sweep.training.models)
    if (std::none_of(ds.models.begin(), ds.models.end(), [&](const Model& m) { return m.name == name; })) {
      std::string examples;
      for (std::size_t i = 0; i < std::min<std::size_t>(3, ds.models.size()); ++i)
        examples += (i ? ", " : "") + ds.models[i].name;
      throw ConfigError(ex.sweep.where.str() + ": sweep.training.models: '" + name +
                        "' is not a model of the dataset; models are named as in the class file (e.g. " + examples +
                        ")");
    }
}

// Before any work: a training or test set with no class of two models scores nothing, which the
// sweep would only find out after computing every descriptor.
void check_sweep_sets(const Experiment& ex, const Dataset& ds) {
  if (!ex.sweep.enabled || ex.sweep.training.mode == TrainingConfig::Mode::none) return;
  std::vector<std::size_t> all(ds.models.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const std::vector<std::size_t> training = detail::pick_training(ex.sweep, ds, all);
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

}  // namespace

void check_experiment_dataset(const Experiment& ex, const Dataset& ds) {
  check_limits(ex, ds);
  check_training_names(ex, ds);
  check_sweep_sets(ex, ds);
}

}  // namespace sfx
