#pragma once

#include <string>
#include <vector>

#include <sfx/experiment.hpp>
#include <sfx/preprocess.hpp>
#include <sfx/registry.hpp>

namespace sfx::cli {

// `--preprocess`/`--step` values (name or name:param=value,...) checked against the step catalogue.
std::vector<PreprocessStep> preprocess_steps_from(const std::vector<std::string>& texts, const std::string& option);
void print_preprocess_report(const std::string& source, const PreprocessReport& report);

// The built-in plugin folder and $SFX_PLUGIN_PATH, then each of `folders` (`--plugin-path`), which
// must exist as an experiment's plugin_paths must (ConfigError otherwise), then the experiment's
// plugin_paths if one is given. The loader's problems are printed as warnings.
void load_plugins(PluginRegistry& registry, const std::vector<std::string>& folders,
                  const Experiment* experiment = nullptr);

std::string command_help(const std::string& command);  // empty if unknown
int run_command(const std::vector<std::string>& args);
int plugins_command(const std::vector<std::string>& args);
int skeleton_command(const std::vector<std::string>& args);
int synth_command(const std::vector<std::string>& args);
int preprocess_command(const std::vector<std::string>& args);
int diagram_command(const std::vector<std::string>& args);

}  // namespace sfx::cli
