#include <sfx/core/registry.hpp>

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <set>

#include <boost/core/demangle.hpp>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <boost/filesystem.hpp>

#include <sfx/core/text.hpp>

namespace sfx {

namespace fs = boost::filesystem;

struct PluginRegistry::Library {
  boost::dll::shared_library handle;
};

PluginRegistry::PluginRegistry() = default;
// Descriptors (and their factories, whose code lives in the libraries) go first; the libraries
// themselves stay mapped (RTLD_NODELETE).
PluginRegistry::~PluginRegistry() {
  plugins_.clear();
  libraries_.clear();
}

namespace {

const std::regex& kebab_case() {
  static const std::regex re("^[a-z][a-z0-9]*(-[a-z0-9]+)*$");
  return re;
}
const std::regex& snake_case() {
  static const std::regex re("^[a-z][a-z0-9]*(_[a-z0-9]+)*$");
  return re;
}

class StagingRegistrar final : public Registrar {
 public:
  StagingRegistrar(std::string origin, std::string lib_name, std::string lib_version)
      : origin_(std::move(origin)), lib_name_(std::move(lib_name)), lib_version_(std::move(lib_version)) {}

  void add(PluginDescriptor descriptor) override {
    validate_descriptor(descriptor, origin_);
    for (const auto& p : staged_)
      if (p.descriptor.kind() == descriptor.kind() && p.descriptor.name == descriptor.name)
        throw PluginError(origin_ + ": registers " + to_string(descriptor.kind()) + " plugin '" + descriptor.name +
                          "' twice");
    staged_.push_back({std::move(descriptor), origin_, lib_name_, lib_version_});
  }
  std::vector<RegisteredPlugin> take() { return std::move(staged_); }

 private:
  std::string origin_, lib_name_, lib_version_;
  std::vector<RegisteredPlugin> staged_;
};

bool in_range(const ParamSpec& spec, double v) {
  return (!spec.min || v >= *spec.min) && (!spec.max || v <= *spec.max);
}

bool is_shared_library(const fs::path& p) {
  // libfoo.so, foo.so, libfoo.so.1
  const std::string name = p.filename().string();
  return name.size() > 3 && (name.rfind(".so") == name.size() - 3 || name.find(".so.") != std::string::npos);
}

}  // namespace

void validate_descriptor(const PluginDescriptor& d, const std::string& origin) {
  const std::string who = origin + ": " + to_string(d.kind()) + " plugin '" + d.name + "'";
  if (!std::regex_match(d.name, kebab_case()))
    throw PluginError(who + ": plugin names must be kebab-case ([a-z0-9] words joined by '-')");
  if (d.version.empty()) throw PluginError(who + ": declares no version");
  // Versions are compared and recorded (results.json, cache keys) as MAJOR.MINOR.PATCH.
  static const std::regex semantic(R"(\d+\.\d+\.\d+([-+][0-9A-Za-z.-]+)?)");
  if (!std::regex_match(d.version, semantic))
    throw PluginError(who + ": version '" + d.version + "' is not of the form MAJOR.MINOR.PATCH (e.g. \"1.0.0\")");
  if (d.summary.empty()) throw PluginError(who + ": declares no summary");
  bool has_factory = std::visit([](const auto& f) { return static_cast<bool>(f); }, d.factory);
  if (!has_factory) throw PluginError(who + ": has no factory");
  std::set<std::string> seen;
  for (const auto& spec : d.params) {
    const std::string where = who + ", parameter '" + spec.name + "'";
    if (!std::regex_match(spec.name, snake_case())) throw PluginError(where + ": parameter names must be snake_case");
    if (!seen.insert(spec.name).second) throw PluginError(where + ": declared twice");
    if (spec.min && spec.max && *spec.min > *spec.max)
      throw PluginError(where + ": its range is empty (min " + format_param_value(*spec.min) + " > max " +
                        format_param_value(*spec.max) + ")");
    if (spec.type == ParamType::choice && spec.choices.empty())
      throw PluginError(where + ": a choice parameter needs at least one choice");
    if (spec.type == ParamType::choice) {
      std::set<std::string> distinct(spec.choices.begin(), spec.choices.end());
      if (distinct.size() != spec.choices.size()) throw PluginError(where + ": lists a choice twice");
    }
    bool type_ok = false;
    switch (spec.type) {
      case ParamType::integer:
        type_ok = std::holds_alternative<std::int64_t>(spec.default_value) &&
                  in_range(spec, static_cast<double>(std::get<std::int64_t>(spec.default_value)));
        break;
      case ParamType::real:
        type_ok = std::holds_alternative<double>(spec.default_value) &&
                  std::isfinite(std::get<double>(spec.default_value)) &&
                  in_range(spec, std::get<double>(spec.default_value));
        break;
      case ParamType::boolean:
        type_ok = std::holds_alternative<bool>(spec.default_value);
        break;
      case ParamType::string:
        type_ok = std::holds_alternative<std::string>(spec.default_value);
        break;
      case ParamType::choice:
        type_ok = std::holds_alternative<std::string>(spec.default_value) && !spec.choices.empty() &&
                  std::count(spec.choices.begin(), spec.choices.end(), std::get<std::string>(spec.default_value)) == 1;
        break;
    }
    if (!type_ok)
      throw PluginError(where + ": its default does not match its declared type " + to_string(spec.type) +
                        ", range or choices");
  }
}

void PluginRegistry::commit(std::vector<RegisteredPlugin> staged, const std::string& path) {
  for (const auto& p : staged) {
    if (const RegisteredPlugin* existing = find(p.descriptor.kind(), p.descriptor.name))
      throw PluginError(path + ": " + to_string(p.descriptor.kind()) + " plugin '" + p.descriptor.name +
                        "' is already registered by " + existing->library_path +
                        "; rename one of them or remove one library from the plugin path");
  }
  for (auto& p : staged) plugins_.push_back(std::move(p));
  std::sort(plugins_.begin(), plugins_.end(), [](const RegisteredPlugin& a, const RegisteredPlugin& b) {
    if (a.descriptor.kind() != b.descriptor.kind()) return a.descriptor.kind() < b.descriptor.kind();
    return a.descriptor.name < b.descriptor.name;
  });
}

void PluginRegistry::add_static(RegisterFunction register_plugins, const std::string& origin) {
  StagingRegistrar registrar(origin, origin, SFX_VERSION_STRING);
  register_plugins(registrar);
  commit(registrar.take(), origin);
}

void PluginRegistry::load_library(const std::string& path) {
  namespace mode = boost::dll::load_mode;
  auto lib = std::make_shared<Library>();
  // RTLD_NODELETE: never unmapped, even when this registry goes away.
  const auto flags = mode::rtld_now | mode::rtld_local | static_cast<mode::type>(RTLD_NODELETE);
  try {
    ::dlerror();
    lib->handle.load(path, flags);
  } catch (const std::exception& e) {
    const char* text = ::dlerror();
    std::string why = text ? std::string(text) : std::string(e.what());
    // Boost.DLL has already taken dlerror()'s text into its message, followed by an unrelated
    // errno string (": Bad file descriptor"): keep only the loader's words.
    const std::string tag = "dlerror system message: ";
    if (const auto b = why.find(tag); b != std::string::npos) {
      const auto end = why.rfind(')');
      if (end != std::string::npos && end > b + tag.size()) why = why.substr(b + tag.size(), end - b - tag.size());
    }
    if (why.compare(0, path.size() + 2, path + ": ") == 0) why.erase(0, path.size() + 2);
    // "undefined symbol: _Z14missing_helperd" -> "... missing_helper(double) (_Z14missing_helperd)"
    static const std::regex mangled(R"(_Z[A-Za-z0-9_]+)");
    std::smatch m;
    if (std::regex_search(why, m, mangled)) {
      const std::string plain = boost::core::demangle(m.str().c_str());
      if (plain != m.str())
        why.replace(static_cast<std::size_t>(m.position()), m.str().size(), plain + " (" + m.str() + ")");
    }
    throw PluginError(path + ": cannot be loaded: " + why);
  }
  if (!lib->handle.has(SFX_PLUGIN_ENTRY_NAME))
    throw PluginError(path + ": not an sfx plugin library (it exports no '" SFX_PLUGIN_ENTRY_NAME
                             "' entry; define it with SFX_PLUGIN_LIBRARY and build with sfx_add_plugin)");
  const PluginInfo* info = nullptr;
  try {
    info = lib->handle.get_alias<PluginInfoFunction>(SFX_PLUGIN_ENTRY_NAME)();
  } catch (const std::exception& e) {
    throw PluginError(path + ": reading its plugin entry failed: " + e.what());
  }
  if (!info) throw PluginError(path + ": its plugin entry returned no information");
  if (info->api_version != SFX_PLUGIN_API_VERSION)
    throw PluginError(path + ": built for sfx plugin API version " + std::to_string(info->api_version) +
                      ", but this sfx uses API version " + std::to_string(SFX_PLUGIN_API_VERSION) +
                      "; rebuild the plugin against this sfx SDK");
  const std::string abi = info->abi_tag ? info->abi_tag : "";
  if (abi != SFX_ABI_TAG)
    throw PluginError(path + ": built with ABI '" + abi +
                      "', but this sfx was built with ABI '" SFX_ABI_TAG
                      "'; rebuild the plugin with the same compiler, standard library and Boost");
  if (!info->register_plugins) throw PluginError(path + ": its plugin entry has no registration function");
  StagingRegistrar registrar(path, info->library_name ? info->library_name : "",
                             info->library_version ? info->library_version : "");
  try {
    info->register_plugins(registrar);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginError(path + ": registration failed: " + e.what());
  }
  auto staged = registrar.take();
  if (staged.empty()) throw PluginError(path + ": registers no plugins");
  commit(std::move(staged), path);
  libraries_.push_back(std::move(lib));
}

void PluginRegistry::load_directory(const std::string& directory) {
  boost::system::error_code ec;
  if (!fs::is_directory(directory, ec)) return;
  std::vector<fs::path> files;
  for (fs::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec))
    if (is_shared_library(it->path()) && fs::is_regular_file(it->path(), ec)) files.push_back(it->path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const std::string path = fs::absolute(f).lexically_normal().string();
    const auto already = loaded_libraries();
    if (std::find(already.begin(), already.end(), path) != already.end()) continue;
    try {
      load_library(path);
    } catch (const Error& e) {
      problems_.push_back({path, e.what()});
    }
  }
}

namespace {

// The folders of SFX_PLUGIN_PATH (colon-separated), in order.
std::vector<std::string> env_plugin_paths() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("SFX_PLUGIN_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t end = s.find(':', start);
      if (end == std::string::npos) end = s.size();
      if (end > start) paths.push_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  return paths;
}

}  // namespace

std::vector<std::string> PluginRegistry::default_search_paths() {
  std::vector<std::string> paths;
  boost::system::error_code ec;
  fs::path exe = boost::dll::program_location(ec);
  if (!ec) paths.push_back((exe.parent_path().parent_path() / SFX_PLUGIN_INSTALL_DIR).lexically_normal().string());
  for (auto& p : env_plugin_paths()) paths.push_back(std::move(p));
  return paths;
}

void PluginRegistry::load_default_paths() {
  const std::vector<std::string> user = env_plugin_paths();
  for (const auto& dir : default_search_paths()) {
    // A wrong SFX_PLUGIN_PATH entry is said, not skipped silently.
    boost::system::error_code ec;
    if (std::count(user.begin(), user.end(), dir) && !fs::is_directory(dir, ec))
      problems_.push_back(
          {dir, "SFX_PLUGIN_PATH names '" + dir + "', which " +
                    (fs::exists(dir, ec) ? "is not a folder; list the folder that holds it" : "does not exist")});
    load_directory(dir);
  }
}

const RegisteredPlugin* PluginRegistry::find(PluginKind kind, const std::string& name) const {
  for (const auto& p : plugins_)
    if (p.descriptor.kind() == kind && p.descriptor.name == name) return &p;
  return nullptr;
}

std::vector<std::string> PluginRegistry::names(PluginKind kind) const {
  std::vector<std::string> out;
  for (const auto& p : plugins_)
    if (p.descriptor.kind() == kind) out.push_back(p.descriptor.name);
  return out;
}

const RegisteredPlugin& PluginRegistry::get(PluginKind kind, const std::string& name) const {
  if (const auto* p = find(kind, name)) return *p;
  const auto available = names(kind);
  std::string msg = std::string("unknown ") + to_string(kind) + " plugin '" + name + "'";
  const auto close = closest_names(name, available);
  if (!close.empty()) msg += "; did you mean " + join_alternatives(close) + "?";
  msg += available.empty() ? " (no " + std::string(to_string(kind)) + " plugins are loaded)"
                           : " (available: " + join_alternatives(available, ", ") + ")";
  // Another kind with that name is a likely mix-up.
  for (PluginKind other : {PluginKind::mapping, PluginKind::measuring, PluginKind::distance, PluginKind::descriptor})
    if (other != kind && find(other, name)) msg += "; '" + name + "' is a " + to_string(other) + " plugin";
  if (!problems_.empty())
    msg += "; " + std::to_string(problems_.size()) + (problems_.size() == 1 ? " plugin library" : " plugin libraries") +
           " failed to load (see `sfx plugins`)";
  throw ConfigError(msg);
}

std::vector<const RegisteredPlugin*> PluginRegistry::plugins() const {
  std::vector<const RegisteredPlugin*> out;
  for (const auto& p : plugins_) out.push_back(&p);
  return out;
}

std::vector<std::string> PluginRegistry::loaded_libraries() const {
  std::set<std::string> libs;
  for (const auto& p : plugins_)
    if (p.library_path.rfind('<', 0) != 0) libs.insert(p.library_path);
  return {libs.begin(), libs.end()};
}

namespace {
template <class Factory, class Result>
Result instantiate(const RegisteredPlugin& plugin, const Params& params, PluginKind kind) {
  const auto* factory = std::get_if<Factory>(&plugin.descriptor.factory);
  if (!factory)
    throw PluginError("plugin '" + plugin.descriptor.name + "' is a " + to_string(plugin.descriptor.kind()) +
                      " plugin, not a " + to_string(kind) + " plugin");
  Result r;
  try {
    r = (*factory)(params);
  } catch (const ConfigError&) {
    throw;                             // the user's parameters, already located in the experiment file
  } catch (const std::exception& e) {  // a bug of the plugin (e.g. reading an undeclared parameter)
    throw PluginError(std::string(to_string(kind)) + " plugin '" + plugin.descriptor.name + "' (" +
                      plugin.library_path + ") failed to initialise: " + e.what());
  }
  if (!r)
    throw PluginError(std::string(to_string(kind)) + " plugin '" + plugin.descriptor.name + "' (" +
                      plugin.library_path + ") returned no object");
  return r;
}
}  // namespace

std::unique_ptr<MappingFunction> make_mapping(const RegisteredPlugin& plugin, const Params& params) {
  return instantiate<MappingFactory, std::unique_ptr<MappingFunction>>(plugin, params, PluginKind::mapping);
}
std::unique_ptr<MeasuringFunction> make_measuring(const RegisteredPlugin& plugin, const Params& params) {
  return instantiate<MeasuringFactory, std::unique_ptr<MeasuringFunction>>(plugin, params, PluginKind::measuring);
}
std::unique_ptr<Distance> make_distance(const RegisteredPlugin& plugin, const Params& params) {
  return instantiate<DistanceFactory, std::unique_ptr<Distance>>(plugin, params, PluginKind::distance);
}
std::unique_ptr<ShapeDescriptor> make_descriptor(const RegisteredPlugin& plugin, const Params& params) {
  return instantiate<DescriptorFactory, std::unique_ptr<ShapeDescriptor>>(plugin, params, PluginKind::descriptor);
}

}  // namespace sfx
