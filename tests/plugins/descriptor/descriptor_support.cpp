#include "descriptor_support.hpp"

#include <sfx/experiment/experiment.hpp>
#include <sfx/geometry/mesh_context.hpp>

namespace sfx::testing {
void register_builtin_plugins(sfx::Registrar&);

namespace {

class Collect : public Registrar {
 public:
  void add(PluginDescriptor d) override { plugins[d.name] = std::move(d); }
  std::map<std::string, PluginDescriptor> plugins;
};

const Collect& builtin() {
  static const Collect c = [] {
    Collect r;
    register_builtin_plugins(r);
    return r;
  }();
  return c;
}

}  // namespace

const PluginDescriptor& builtin_plugin(const std::string& name) {
  const auto it = builtin().plugins.find(name);
  if (it == builtin().plugins.end()) throw PluginError("no built-in plugin '" + name + "'");
  return it->second;
}

Params descriptor_params(const std::string& name, const std::map<std::string, std::string>& raw) {
  std::vector<RawParam> values;
  for (const auto& [key, text] : raw) {
    RawParam p;
    p.name = key;
    p.text = text;
    p.where = p.key_where = {"test.yaml", 1, 1};
    values.push_back(p);
  }
  return resolve_params(builtin_plugin(name).params, values, name, {"test.yaml", 1, 1});
}

std::unique_ptr<ShapeDescriptor> make_descriptor(const std::string& name,
                                                 const std::map<std::string, std::string>& raw) {
  return std::get<DescriptorFactory>(builtin_plugin(name).factory)(descriptor_params(name, raw));
}

std::vector<double> describe(const ShapeDescriptor& descriptor, const TriangleMesh& mesh) {
  const LazyMeshContext context(mesh);
  return descriptor.evaluate(mesh, context);
}

}  // namespace sfx::testing
