// The plugin registry: discovers plugin libraries (Boost.DLL), checks their API version and ABI
// tag, and keeps every descriptor by (kind, name). Libraries are loaded with RTLD_NODELETE, so
// their code stays mapped for the life of the process: objects and exceptions created by a
// plugin can never outlive the code that implements them.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <sfx/plugin.hpp>

namespace sfx {

struct RegisteredPlugin {
  PluginDescriptor descriptor;
  std::string library_path;  // file it came from, or "<static>" for linked-in plugins
  std::string library_name;
  std::string library_version;
};

// A library that was found but not used (bad API/ABI, duplicate name, failed to load, ...).
struct PluginLoadProblem {
  std::string path;
  std::string message;
};

class PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  // Registers plugins linked into the program (tests, static builds).
  void add_static(RegisterFunction register_plugins, const std::string& origin = "<static>");

  // Loads one library. Throws PluginError (naming the file) if it cannot be used; on error
  // nothing of that library is registered.
  void load_library(const std::string& path);

  // Loads every shared library directly inside `directory` (sorted by name). Problems are
  // recorded (problems()) and the others still load. A missing directory is not an error.
  void load_directory(const std::string& directory);

  // Built-in plugin folder next to the executable, then $SFX_PLUGIN_PATH (colon-separated).
  static std::vector<std::string> default_search_paths();
  void load_default_paths();

  const RegisteredPlugin* find(PluginKind kind, const std::string& name) const;
  // Throws ConfigError "unknown mapping function 'x'; did you mean 'y'? (available: ...)".
  const RegisteredPlugin& get(PluginKind kind, const std::string& name) const;

  std::vector<const RegisteredPlugin*> plugins() const;  // sorted by kind, then name
  std::vector<std::string> names(PluginKind kind) const;
  const std::vector<PluginLoadProblem>& problems() const { return problems_; }
  std::vector<std::string> loaded_libraries() const;

 private:
  void commit(std::vector<RegisteredPlugin> staged, const std::string& path);

  struct Library;
  std::vector<std::shared_ptr<Library>> libraries_;
  std::vector<RegisteredPlugin> plugins_;
  std::vector<PluginLoadProblem> problems_;
};

// Checks a descriptor's own consistency (name format, version, schema defaults within range...).
// Throws PluginError naming `origin`.
void validate_descriptor(const PluginDescriptor& descriptor, const std::string& origin);

// Instantiate a plugin (factory called with params already checked by the caller).
std::unique_ptr<MappingFunction> make_mapping(const RegisteredPlugin& plugin, const Params& params);
std::unique_ptr<MeasuringFunction> make_measuring(const RegisteredPlugin& plugin, const Params& params);
std::unique_ptr<Distance> make_distance(const RegisteredPlugin& plugin, const Params& params);
std::unique_ptr<ShapeDescriptor> make_descriptor(const RegisteredPlugin& plugin, const Params& params);

}  // namespace sfx
