// Stage 2 of `sfx run`: what the run computes. One plugin object per instance, the distinct
// (mapping, measuring) pairs behind the descriptors, the items (models, then robustness copies)
// and the cache keys. The key of a size function is the mesh content hash plus every plugin name,
// version, parameter and code hash plus the skeleton settings, so a changed parameter recomputes
// exactly what depends on it.
#include <dlfcn.h>

#include <algorithm>
#include <map>

#include <sfx/cache/cache.hpp>
#include <sfx/core/registry.hpp>

#include "experiment/steps.hpp"
#include "stages.hpp"

namespace sfx::detail {

namespace {

// The code behind cached results: the content hash of the library holding sfx's own stages
// (libsfx, or the executable it is linked into), and of each plugin library. A rebuilt library
// keeps its name and version but not its bytes, so the old build's results are not reused.
std::string framework_code_hash() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<const void*>(&make_plan), &info) == 0 || !info.dli_fname) return "unknown";
  try {
    return file_content_hash(info.dli_fname);
  } catch (const std::exception&) {
    return "unknown";
  }
}

std::string library_code_hash(const RegisteredPlugin& plugin) {
  if (plugin.library_path.empty() || plugin.library_path[0] == '<')
    return "static";  // linked in: the framework's hash covers it
  try {
    return file_content_hash(plugin.library_path);
  } catch (const std::exception&) {
    return "unknown:" + plugin.library_path;
  }
}

std::string plugin_key(const PluginInstance& inst, const std::string& code) {
  return inst.plugin + "@" + inst.resolved->descriptor.version + "{" + inst.params.canonical() + "}#" + code;
}

std::size_t index_of(const std::vector<PluginInstance>& v, const std::string& id) {
  return static_cast<std::size_t>(std::find_if(v.begin(), v.end(), [&](const auto& p) { return p.id == id; }) -
                                  v.begin());
}

// A plugin's own check of its parameters (beyond the schema's ranges) is located at its entry.
template <class Make>
auto located(const PluginInstance& inst, Make make) {
  try {
    return make();
  } catch (const ConfigError& e) {
    throw ConfigError(inst.where.str() + ": " + inst.id + " (plugin " + inst.plugin + "): " + e.what());
  }
}

void make_plugin_objects(const Experiment& ex, RunPlan& plan) {
  for (const auto& m : ex.mappings)
    plan.mappings.push_back(located(m, [&] { return make_mapping(*m.resolved, m.params); }));
  for (const auto& m : ex.measurings)
    plan.measurings.push_back(located(m, [&] { return make_measuring(*m.resolved, m.params); }));
  for (const auto& m : ex.distances)
    plan.distances.push_back(located(m, [&] { return make_distance(*m.resolved, m.params); }));
  for (const auto& m : ex.shapes)
    plan.shapes.push_back(located(m, [&] { return make_descriptor(*m.resolved, m.params); }));
}

void make_pairs(const Experiment& ex, RunPlan& plan) {
  constexpr std::size_t none = static_cast<std::size_t>(-1);
  for (const auto& d : ex.descriptors) {
    plan.shape_of_descriptor.push_back(d.shape.empty() ? none : index_of(ex.shapes, d.shape));
    if (!d.is_size_function()) {
      plan.pair_of_descriptor.push_back(none);
      continue;
    }
    const Pair p{index_of(ex.mappings, d.mapping), index_of(ex.measurings, d.measuring)};
    auto it = std::find_if(plan.pairs.begin(), plan.pairs.end(),
                           [&](const Pair& q) { return q.mapping == p.mapping && q.measuring == p.measuring; });
    if (it == plan.pairs.end()) it = plan.pairs.insert(plan.pairs.end(), p);
    plan.pair_of_descriptor.push_back(static_cast<std::size_t>(it - plan.pairs.begin()));
  }
}

void make_keys(const Experiment& ex, RunPlan& plan) {
  const std::string framework_code = framework_code_hash();
  std::map<std::string, std::string> library_hashes;
  auto instance_key = [&](const PluginInstance& inst) {
    auto it = library_hashes.find(inst.resolved->library_path);
    if (it == library_hashes.end())
      it = library_hashes.emplace(inst.resolved->library_path, library_code_hash(*inst.resolved)).first;
    return plugin_key(inst, framework_code + "/" + it->second);
  };
  for (const auto& m : ex.mappings) plan.mapping_keys.push_back(instance_key(m));
  for (const auto& m : ex.measurings) plan.measuring_keys.push_back(instance_key(m));
  for (const auto& m : ex.shapes) plan.shape_keys.push_back(instance_key(m));
  for (const auto& m : ex.distances) plan.distance_keys.push_back(instance_key(m));
  plan.skeleton_key = ex.skeleton.canonical();
  plan.skeleton.levels = ex.skeleton.levels;
  plan.skeleton.explicit_levels = ex.skeleton.explicit_levels;
  plan.skeleton.refine = ex.skeleton.refine;
  plan.skeleton.max_refinement_rounds = ex.skeleton.max_refinement_rounds;
  plan.preprocess = preprocess_steps_of(ex.preprocess);
  plan.preprocess_key = canonical_steps(ex.preprocess);
}

// The dataset's models, then each variant's copies of the chosen models; the pairs the copies
// need are those of the robustness descriptors (all of them when none are named).
void make_items(const Experiment& ex, const Dataset& ds, RunPlan& plan) {
  for (std::size_t i = 0; i < ds.models.size(); ++i) plan.items.push_back({i, -1});
  const auto& rob = ex.robustness;
  const std::vector<std::size_t> sources = pick_variant_models(rob, ds);
  for (std::size_t v = 0; v < rob.variants.size(); ++v)
    for (std::size_t q : sources) plan.items.push_back({q, static_cast<int>(v)});
  plan.variant_pair.assign(plan.pairs.size(), 0);
  plan.robustness_descriptor.assign(ex.descriptors.size(), 0);
  for (std::size_t d = 0; d < ex.descriptors.size(); ++d)
    if (!ex.descriptors[d].is_size_function()) {
      continue;  // variants are retrieved by size functions
    } else if (rob.descriptors.empty() ||
               std::count(rob.descriptors.begin(), rob.descriptors.end(), ex.descriptors[d].id())) {
      plan.variant_pair[plan.pair_of_descriptor[d]] = 1;
      plan.robustness_descriptor[d] = 1;
    }
}

}  // namespace

RunPlan make_plan(const Experiment& ex, const Dataset& ds) {
  RunPlan plan;
  make_plugin_objects(ex, plan);
  make_pairs(ex, plan);
  make_keys(ex, plan);
  make_items(ex, ds, plan);
  return plan;
}

std::size_t RunPlan::distance_index(const Experiment& ex, const std::string& id) const {
  return index_of(ex.distances, id);
}

std::string RunPlan::item_name(const Experiment& ex, const Dataset& ds, std::size_t it) const {
  const Item& item = items[it];
  return ds.models[item.model].name +
         (item.variant < 0 ? "" : " [" + ex.robustness.variants[static_cast<std::size_t>(item.variant)].name + "]");
}

}  // namespace sfx::detail
