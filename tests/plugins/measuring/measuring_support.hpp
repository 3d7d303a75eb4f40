// Helpers for the measuring-function tests: the built-in plugins collected through a Registrar,
// and evaluation of one plugin (by name) on a graph.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <sfx/plugin.hpp>

namespace sfx::testing {
void register_builtin_plugins(sfx::Registrar& registrar);
}  // namespace sfx::testing

namespace sfx::test {

class CollectingRegistrar : public Registrar {
 public:
  void add(PluginDescriptor descriptor) override { descriptors.push_back(std::move(descriptor)); }
  std::vector<PluginDescriptor> descriptors;
};

inline const std::vector<PluginDescriptor>& builtin_plugins() {
  static const std::vector<PluginDescriptor> all = [] {
    CollectingRegistrar r;
    sfx::testing::register_builtin_plugins(r);
    return r.descriptors;
  }();
  return all;
}

inline const PluginDescriptor* find_plugin(PluginKind kind, const std::string& name) {
  for (const auto& d : builtin_plugins())
    if (d.kind() == kind && d.name == name) return &d;
  return nullptr;
}

inline std::unique_ptr<MeasuringFunction> make_measure(const std::string& name) {
  const auto* d = find_plugin(PluginKind::measuring, name);
  if (!d) throw std::runtime_error("measuring plugin '" + name + "' is not among the built-in plugins");
  return std::get<MeasuringFactory>(d->factory)(default_params(d->params));
}

inline std::vector<double> measure(const std::string& name, const SkeletalGraph& graph,
                                   const TriangleMesh& mesh = {}, const ScalarField& f = {}) {
  return make_measure(name)->evaluate(SizeGraphInput{mesh, f, graph});
}

// The paper's measuring functions plus mapping-value; the bbox-pair-* ones need a mesh.
inline const std::vector<std::string>& graph_only_measures() {
  static const std::vector<std::string> names = {
      "area",         "radius-min",     "radius-max",   "radius-avg",   "boundary-up-length",
      "boundary-down-length", "cone-up-area", "cone-down-area", "mapping-value"};
  return names;
}

}  // namespace sfx::test
