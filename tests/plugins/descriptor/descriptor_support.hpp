// Shared by the descriptor plugin tests: the built-in descriptors by name, made with parameters
// written as in an experiment file (checked against the schema), and evaluated with a context.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <sfx/mesh.hpp>
#include <sfx/plugin.hpp>

namespace sfx::testing {

const PluginDescriptor& builtin_plugin(const std::string& name);

// Params of `name` from raw text values (ConfigError if the schema refuses one).
Params descriptor_params(const std::string& name, const std::map<std::string, std::string>& raw = {});

std::unique_ptr<ShapeDescriptor> make_descriptor(const std::string& name,
                                                 const std::map<std::string, std::string>& raw = {});

// evaluate() with a fresh context for `mesh`, as the framework calls it.
std::vector<double> describe(const ShapeDescriptor& descriptor, const TriangleMesh& mesh);

}  // namespace sfx::testing
