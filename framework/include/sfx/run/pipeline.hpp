// `sfx run`: the whole job of an experiment file, as one function of (experiment, plugins,
// options). Stages (framework/src/experiment/stages.hpp): dataset → per model (load, mapping f,
// skeletal graph G^f once per mapping, measuring φ, size function; shape descriptors) → distance
// matrices → retrieval evaluation → sweep → fusion → robustness → outputs.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include <sfx/experiment/experiment.hpp>
#include <sfx/experiment/results.hpp>

namespace sfx {

class PluginRegistry;

struct RunOptions {
  int threads = 0;      // 0 = all cores; more than the cores counts as all of them
  std::string out_dir;  // overrides output.dir when non-empty
  bool quiet = false;
  bool strict = false;  // first model failure stops the run (exit 1)
  bool use_cache = true;
  std::function<void(const std::string&)> log;  // progress and warnings; default: stderr
};

RunResult run_experiment(const Experiment& experiment, const PluginRegistry& registry, const RunOptions& options);

}  // namespace sfx
