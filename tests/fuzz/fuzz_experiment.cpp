// libFuzzer target: the experiment-file loader (YAML parse, structural validation, then plugin
// names and parameters resolved against a registry). The registry holds stand-ins with the
// schemas of the built-in plugins (no geometry is linked: their factories are never called) plus
// one plugin with a parameter of every type, so every resolve_params branch is reachable.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include <sfx/core/registry.hpp>
#include <sfx/error.hpp>
#include <sfx/experiment/experiment.hpp>

namespace {

struct NoMapping final : sfx::MappingFunction {
  explicit NoMapping(const sfx::Params&) {}
  sfx::ScalarField evaluate(const sfx::TriangleMesh&) const override { return {}; }
};
struct NoMeasuring final : sfx::MeasuringFunction {
  explicit NoMeasuring(const sfx::Params&) {}
  std::vector<double> evaluate(const sfx::SizeGraphInput&) const override { return {}; }
};
struct NoDistance final : sfx::Distance {
  explicit NoDistance(const sfx::Params&) {}
  double evaluate(const sfx::SizeFunction&, const sfx::SizeFunction&) const override { return 0; }
};

sfx::ParamSpec geodesic() {
  return sfx::ParamSpec::choice("geodesic", "heat", {"heat", "exact", "dijkstra"}, "solver");
}

void register_stand_ins(sfx::Registrar& r) {
  using sfx::ParamSpec;
  for (const char* name : {"barycenter-distance", "bounding-sphere-distance"})
    r.add(sfx::make_mapping_plugin<NoMapping>({name, "1.0.0", "stand-in", "", {}}));
  r.add(sfx::make_mapping_plugin<NoMapping>(
      {"integral-geodesic", "1.0.0", "stand-in", "", {ParamSpec::integer("samples", 48, 1, 4096, "b_i"), geodesic()}}));
  r.add(sfx::make_mapping_plugin<NoMapping>(
      {"curvature-geodesic",
       "1.0.0",
       "stand-in",
       "",
       {ParamSpec::real("scale", 0.3, 0.01, 2, "r"), ParamSpec::real("threshold", 0.3, 0.01, 1, "t"), geodesic()}}));
  for (const char* name :
       {"area", "radius-min", "radius-max", "radius-avg", "boundary-up-length", "boundary-down-length", "cone-up-area",
        "cone-down-area", "bbox-pair-1", "bbox-pair-2", "bbox-pair-3", "mapping-value"})
    r.add(sfx::make_measuring_plugin<NoMeasuring>({name, "1.0.0", "stand-in", "", {}}));
  r.add(sfx::make_distance_plugin<NoDistance>({"matching", "1.0.0", "stand-in", "", {}}));
  r.add(sfx::make_distance_plugin<NoDistance>({"hausdorff", "1.0.0", "stand-in", "", {}}));
  r.add(sfx::make_distance_plugin<NoDistance>(
      {"wasserstein",
       "1.0.0",
       "stand-in",
       "",
       {ParamSpec::real("p", 1, 1, std::nullopt, "p"), ParamSpec::real("internal_p", 0, 0, std::nullopt, "q")}}));
  r.add(sfx::make_measuring_plugin<NoMeasuring>(
      {"every-type",
       "1.0.0",
       "stand-in",
       "",
       {ParamSpec::integer("n", 3, -5, 5, "int"), ParamSpec::real("x", 0.5, std::nullopt, 1e6, "real"),
        ParamSpec::boolean("flag", false, "bool"), ParamSpec::string("label", "a", "string"),
        ParamSpec::choice("mode", "fast", {"fast", "slow", "careful"}, "choice")}}));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static sfx::PluginRegistry* registry = [] {
    auto* r = new sfx::PluginRegistry;
    r->add_static(&register_stand_ins);
    return r;
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    sfx::Experiment ex = sfx::parse_experiment_text(text, "/nonexistent/fuzz/experiment.yaml");
    // plugin_paths would dlopen whatever the input names: loading is tested with real files in
    // tests/unit/registry, not here.
    ex.plugin_paths.clear();
    sfx::resolve_experiment(ex, *registry);
    (void)ex.skeleton.canonical();
    for (const auto* pool : {&ex.mappings, &ex.measurings, &ex.distances})
      for (const auto& inst : *pool) (void)inst.params.canonical();
  } catch (const sfx::Error&) {
    // ConfigError naming file:line:column is the expected outcome for bad files.
  }
  return 0;
}
