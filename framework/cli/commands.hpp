#pragma once

#include <functional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include <sfx/core/registry.hpp>
#include <sfx/experiment/experiment.hpp>
#include <sfx/preprocess/preprocess.hpp>

namespace sfx::cli {

namespace po = boost::program_options;

// An argument given by position (EXPERIMENT.yaml, MESH, FILE). program_options parses it as the
// hidden option `option`; the usage line and the help show `metavar`.
struct Operand {
  std::string option;
  std::string metavar;
  std::string doc;
};

// One `sfx` command. Its usage line and option list are generated from `options`, so the help
// cannot drift from what the command accepts; only `summary` and `description` are prose.
// Options marked required() appear unbracketed in the usage line, composing() ones with "...".
struct Command {
  std::string name;
  std::string summary;      // one line, for `sfx help`
  std::string description;  // lines shown after the usage line, each starting with two spaces
  std::vector<Operand> operands;
  std::function<po::options_description()> options;  // the named options, as listed
  std::function<int(const po::variables_map&)> run;
};

// Every command, in the order `sfx help` lists them.
const std::vector<Command>& commands();
const Command* find_command(const std::string& name);  // nullptr if unknown

// "sfx NAME OPERAND [--opt VALUE]..." wrapped to the terminal width, continuation lines indented.
std::string usage_line(const Command& command, std::size_t indent);
// `sfx help NAME` for a command: usage line, description, operands and the option list.
std::string command_help(const Command& command);
// The text of `sfx help TOPIC` (a command or preprocess-steps), empty if there is none.
std::string help_topic(const std::string& topic);
// `sfx help` without a topic.
std::string overview();

// The command line of `command` (without its name) parsed against its operands and options:
// throws po::error on an unknown option, a stray word or a missing required option.
po::variables_map parse_command_line(const Command& command, const std::vector<std::string>& args);

// The value of option `name`, or `fallback` when it was not given and has no default.
template <class T>
T option_value(const po::variables_map& vm, const std::string& name, const T& fallback = T()) {
  const auto it = vm.find(name);
  return it == vm.end() || it->second.empty() ? fallback : it->second.as<T>();
}

// `--preprocess`/`--step` values (name or name:param=value,...) checked against the step catalogue.
std::vector<PreprocessStep> preprocess_steps_from(const std::vector<std::string>& texts, const std::string& option);
void print_preprocess_report(const std::string& source, const PreprocessReport& report);

// The built-in plugin folder and $SFX_PLUGIN_PATH, then each of `folders` (`--plugin-path`), which
// must exist as an experiment's plugin_paths must (ConfigError otherwise), then the experiment's
// plugin_paths if one is given. The loader's problems are printed as warnings.
void load_plugins(PluginRegistry& registry, const std::vector<std::string>& folders,
                  const Experiment* experiment = nullptr);

// The commands' definitions, one per *_command.cpp.
Command run_command();
Command plugins_command();
Command skeleton_command();
Command preprocess_command();
Command synth_command();
Command diagram_command();

}  // namespace sfx::cli
