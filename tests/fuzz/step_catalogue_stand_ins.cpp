// Stand-ins for the preprocess/degrade step catalogues, for fuzz_experiment only: the real ones
// live beside the CGAL step implementations (framework/src/preprocess/), which the loader fuzzer
// must not compile. A few steps with parameters of each type keep every resolve_steps branch
// reachable; the real schemas are tested in tests/integration/preprocess.
#include <sfx/degrade.hpp>
#include <sfx/preprocess.hpp>

namespace sfx {

const std::vector<PreprocessStepInfo>& preprocess_steps() {
  static const std::vector<PreprocessStepInfo> steps = {
      {"orient", "stand-in",
       {ParamSpec::real("merge_tolerance", 1e-6, 0.0, 0.1, "r"), ParamSpec::boolean("outward", true, "b")}},
      {"stitch", "stand-in", {}},
      {"fill-holes", "stand-in", {ParamSpec::integer("max_hole_edges", 200, 3, 1e6, "i")}}};
  return steps;
}

const PreprocessStepInfo* find_preprocess_step(const std::string& name) {
  const std::string key = name == "from-soup" ? std::string("orient") : name;
  for (const auto& info : preprocess_steps())
    if (info.name == key) return &info;
  return nullptr;
}

const std::vector<DegradeStepInfo>& degrade_steps() {
  static const std::vector<DegradeStepInfo> steps = {
      {"noise", "stand-in", {ParamSpec::real("sigma", 0.01, 0.0, 1.0, "r"), ParamSpec::integer("seed", 1, 0, 1e9, "i")}},
      {"flip-faces", "stand-in", {ParamSpec::choice("which", "some", {"some", "all"}, "c")}}};
  return steps;
}

const DegradeStepInfo* find_degrade_step(const std::string& name) {
  for (const auto& info : degrade_steps())
    if (info.name == name) return &info;
  return nullptr;
}

}  // namespace sfx
