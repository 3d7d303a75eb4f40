// Helpers for the measuring-function tests: the built-in measuring plugins by name (from the
// collected registration, support/builtin_plugins.hpp) and evaluation of one plugin on a graph.
#pragma once

#include <string>
#include <vector>

#include <sfx/plugin.hpp>

#include "support/builtin_plugins.hpp"

namespace sfx::test {

inline const PluginDescriptor* find_plugin(PluginKind kind, const std::string& name) {
  return sfx::testing::builtin_plugins().find(kind, name);
}

inline std::unique_ptr<MeasuringFunction> make_measure(const std::string& name) {
  return sfx::testing::builtin_plugins().make<MeasuringFunction>(name);
}

inline std::vector<double> measure(const std::string& name, const SkeletalGraph& graph, const TriangleMesh& mesh = {},
                                   const ScalarField& f = {}) {
  return make_measure(name)->evaluate(SizeGraphInput{mesh, f, graph});
}

// Every built-in measuring plugin.
inline const std::vector<std::string>& all_measures() {
  static const std::vector<std::string> names = sfx::testing::builtin_plugins().names(PluginKind::measuring);
  return names;
}

// Those that read the graph only: all but the bbox-pair-* ones, which need the mesh's box.
inline const std::vector<std::string>& graph_only_measures() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& n : all_measures())
      if (n.rfind("bbox-pair-", 0) != 0) out.push_back(n);
    return out;
  }();
  return names;
}

}  // namespace sfx::test
