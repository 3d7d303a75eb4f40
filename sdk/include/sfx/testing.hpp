// Test support for plugin authors: drive a plugin library through the interfaces sfx uses,
// without loading it. Compiled into a test, SFX_PLUGIN_LIBRARY(ID, ...) defines
// `void sfx_register_ID(sfx::Registrar&)`; call it with a CollectingRegistrar, then build the
// plugins through their factories. Header-only, so an out-of-tree plugin's test needs only the SDK.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <sfx/error.hpp>
#include <sfx/params.hpp>
#include <sfx/plugin.hpp>

namespace sfx::testing {

// Keeps every descriptor it is given, in registration order. A second plugin of one kind and
// name throws PluginError, as the framework's registry does.
class CollectingRegistrar : public Registrar {
 public:
  void add(PluginDescriptor descriptor) override {
    if (find(descriptor.kind(), descriptor.name))
      throw PluginError(std::string("registers ") + to_string(descriptor.kind()) + " plugin '" + descriptor.name +
                        "' twice");
    plugins_.push_back(std::move(descriptor));
  }

  const std::vector<PluginDescriptor>& plugins() const { return plugins_; }

  // The plugin `name` of `kind`, or of any kind; nullptr if none was registered.
  const PluginDescriptor* find(PluginKind kind, const std::string& name) const {
    for (const auto& d : plugins_)
      if (d.kind() == kind && d.name == name) return &d;
    return nullptr;
  }
  const PluginDescriptor* find(const std::string& name) const {
    for (const auto& d : plugins_)
      if (d.name == name) return &d;
    return nullptr;
  }

  // The names of the plugins of `kind`, in registration order (lists for tests that cover every
  // plugin of a kind, so that a new plugin is covered without editing the test).
  std::vector<std::string> names(PluginKind kind) const {
    std::vector<std::string> out;
    for (const auto& d : plugins_)
      if (d.kind() == kind) out.push_back(d.name);
    return out;
  }

  // The plugin `name` of kind `Interface` (MappingFunction, MeasuringFunction or Distance) built
  // by its factory with the schema's defaults, overridden by `overrides` (not checked against the
  // schema, so a test can pass what the framework would refuse). Throws PluginError if there is
  // no such plugin.
  template <class Interface>
  std::unique_ptr<Interface> make(const std::string& name, const Params& overrides = {}) const {
    using Factory = std::function<std::unique_ptr<Interface>(const Params&)>;
    const PluginDescriptor* d = find(name);
    if (!d || !std::holds_alternative<Factory>(d->factory))
      throw PluginError("no " + std::string(kind_name<Interface>()) + " plugin named '" + name + "' was registered");
    Params params = default_params(d->params);
    for (const auto& [key, value] : overrides.values()) params.set(key, value);
    return std::get<Factory>(d->factory)(params);
  }

 private:
  template <class Interface>
  static const char* kind_name() {
    if constexpr (std::is_same_v<Interface, MappingFunction>)
      return "mapping";
    else if constexpr (std::is_same_v<Interface, MeasuringFunction>)
      return "measuring";
    else
      return "distance";
  }

  std::vector<PluginDescriptor> plugins_;
};

}  // namespace sfx::testing
