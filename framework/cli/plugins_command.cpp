// `sfx plugins`: every loaded plugin with its summary, version, library and parameter schema.
#include <iostream>
#include <optional>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <sfx/core/registry.hpp>
#include <sfx/error.hpp>
#include <sfx/experiment/experiment.hpp>

#include <filesystem>

#include "commands.hpp"

namespace po = boost::program_options;

namespace sfx::cli {

namespace {

nlohmann::json to_json(const ParamValue& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

nlohmann::json to_json(const RegisteredPlugin& p) {
  const auto& d = p.descriptor;
  nlohmann::json params = nlohmann::json::array();
  for (const auto& s : d.params) {
    nlohmann::json j = {
        {"name", s.name}, {"type", to_string(s.type)}, {"default", to_json(s.default_value)}, {"doc", s.doc}};
    if (s.min) j["min"] = *s.min;
    if (s.max) j["max"] = *s.max;
    if (!s.choices.empty()) j["choices"] = s.choices;
    params.push_back(j);
  }
  return {{"kind", to_string(d.kind())},
          {"name", d.name},
          {"version", d.version},
          {"summary", d.summary},
          {"doc", d.doc},
          {"library", p.library_path},
          {"library_name", p.library_name},
          {"library_version", p.library_version},
          {"params", params}};
}

void print_text(const RegisteredPlugin& p) {
  const auto& d = p.descriptor;
  std::cout << to_string(d.kind()) << "  " << d.name << " " << d.version << "\n"
            << "    " << d.summary << "\n"
            << "    library: " << p.library_path << "\n";
  for (const auto& s : d.params) {
    std::cout << "    - " << s.name << " (" << to_string(s.type) << ", default " << format_param_value(s.default_value);
    if (s.min || s.max) std::cout << ", range " << format_param_range(s);
    if (!s.choices.empty()) {
      std::cout << ", one of";
      for (const auto& c : s.choices) std::cout << " " << c;
    }
    std::cout << "): " << s.doc << "\n";
  }
}

}  // namespace

void load_plugins(PluginRegistry& registry, const std::vector<std::string>& folders, const Experiment* experiment) {
  registry.load_default_paths();
  for (const auto& dir : folders) {
    if (!std::filesystem::is_directory(dir))
      throw ConfigError("plugin folder '" + dir + "' is not a folder (--plugin-path)");
    registry.load_directory(dir);
  }
  if (experiment) load_plugin_paths(*experiment, registry);
  for (const auto& problem : registry.problems()) std::cerr << "sfx: warning: " << problem.message << "\n";
}

namespace {

po::options_description plugins_options() {
  po::options_description d;
  d.add_options()("kind", po::value<std::string>()->value_name("mapping|measuring|distance|descriptor"),
                  "only this kind")("json", "print JSON")("doc", "include each plugin's long documentation")(
      "plugin-path", po::value<std::vector<std::string>>()->value_name("DIR")->composing(),
      "also load the plugins in this folder")(
      "experiment", po::value<std::string>()->value_name("EXPERIMENT.yaml"),
      "also load the folders of this experiment's plugin_paths (as `sfx run` does)");
  return d;
}

int run(const po::variables_map& vm) {
  const std::string kind = option_value<std::string>(vm, "kind");
  const std::string experiment = option_value<std::string>(vm, "experiment");
  const auto folders = option_value<std::vector<std::string>>(vm, "plugin-path");

  std::optional<PluginKind> only;
  if (!kind.empty()) {
    if (kind == "mapping")
      only = PluginKind::mapping;
    else if (kind == "measuring")
      only = PluginKind::measuring;
    else if (kind == "distance")
      only = PluginKind::distance;
    else if (kind == "descriptor")
      only = PluginKind::descriptor;
    else {
      std::cerr << "sfx plugins: --kind must be mapping, measuring, distance or descriptor, not '" << kind << "'\n";
      return 2;
    }
  }

  std::optional<Experiment> ex;  // its plugin_paths, resolved against its folder as sfx run does
  if (!experiment.empty()) ex = parse_experiment(experiment);
  PluginRegistry registry;
  load_plugins(registry, folders, ex ? &*ex : nullptr);

  if (vm.count("json")) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto* p : registry.plugins())
      if (!only || p->descriptor.kind() == *only) out.push_back(to_json(*p));
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::size_t shown = 0;
  for (const auto* p : registry.plugins()) {
    if (only && p->descriptor.kind() != *only) continue;
    print_text(*p);
    if (vm.count("doc")) std::cout << "    " << p->descriptor.doc << "\n";
    ++shown;
  }
  if (shown == 0) {
    std::cerr << "sfx: no plugins found; searched:";
    for (const auto& d : PluginRegistry::default_search_paths()) std::cerr << " " << d;
    for (const auto& d : folders) std::cerr << " " << d;
    if (ex)
      for (const auto& d : ex->plugin_paths) std::cerr << " " << d;
    std::cerr << "\n";
  }
  return 0;
}

}  // namespace

Command plugins_command() {
  return {"plugins",
          "list the loaded plugins with their parameters",
          "  Lists the plugins found in the built-in plugin folder and in $SFX_PLUGIN_PATH (colon-separated),\n"
          "  then in each --plugin-path folder and in the experiment's plugin_paths (as `sfx run` loads\n"
          "  them), with version, library file and every parameter (type, default, range or choices, doc).\n",
          {},
          plugins_options,
          run};
}

}  // namespace sfx::cli
