// Seeded samples of a dataset: the sweep's training models and the models that get robustness
// variants, drawn per class so that one class's sample depends on nothing else.
#include <algorithm>
#include <random>

#include "sampling.hpp"

#include <sfx/error.hpp>

namespace sfx::detail {

// Each class draws from its own generator, seeded by the seed and the class name, among its
// members sorted by name: the sample of one class depends neither on the order of the class file
// nor on the other classes (a class added, removed or lost to failures changes no other class's
// sample). Fisher-Yates with our own draws: std::shuffle's sequence is not specified across
// libraries.
void draw_per_class(std::vector<std::size_t>& members, const Dataset& ds, const std::string& class_name,
                    std::uint64_t seed, std::size_t k) {
  std::sort(members.begin(), members.end(),
            [&](std::size_t a, std::size_t b) { return ds.models[a].name < ds.models[b].name; });
  if (k >= members.size()) return;
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the class name (a seed, not a hash to keep)
  for (unsigned char ch : class_name) h = (h ^ ch) * 1099511628211ull;
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(h), static_cast<std::uint32_t>(h >> 32)};
  std::mt19937_64 rng(sequence);
  for (std::size_t j = members.size(); j > 1; --j) std::swap(members[j - 1], members[rng() % j]);
  members.resize(k);
}

std::vector<std::size_t> pick_training(const SweepConfig& sweep, const Dataset& ds,
                                       const std::vector<std::size_t>& candidates) {
  std::vector<std::size_t> out;
  if (sweep.training.mode == TrainingConfig::Mode::models) {
    for (const auto& name : sweep.training.models) {
      auto it =
          std::find_if(candidates.begin(), candidates.end(), [&](std::size_t i) { return ds.models[i].name == name; });
      if (it == candidates.end())
        throw DataError("sweep.training.models: '" + name + "' failed (see above), so it cannot be a training model");
      if (ds.models[*it].label < 0)
        throw ConfigError(
            sweep.where.str() + ": sweep.training.models: '" + name +
            "' is a distractor (it has no class), so it cannot be a training query; name labelled models");
      out.push_back(*it);
    }
  } else if (sweep.training.mode == TrainingConfig::Mode::per_class) {
    for (std::size_t c = 0; c < ds.class_names.size(); ++c) {
      std::vector<std::size_t> members;
      for (std::size_t i : candidates)
        if (ds.models[i].label == static_cast<int>(c)) members.push_back(i);
      draw_per_class(members, ds, ds.class_names[c], sweep.training.seed, sweep.training.per_class);
      out.insert(out.end(), members.begin(), members.end());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Labelled models whose class has another member (so the variant is a scorable query),
// `per_class` of them per class drawn with the seed (0 = all).
std::vector<std::size_t> pick_variant_models(const RobustnessConfig& rob, const Dataset& ds) {
  std::vector<std::size_t> out;
  if (rob.variants.empty()) return out;
  for (std::size_t c = 0; c < ds.class_names.size(); ++c) {
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < ds.models.size(); ++i)
      if (ds.models[i].label == static_cast<int>(c)) members.push_back(i);
    if (members.size() < 2) continue;
    if (rob.per_class > 0) draw_per_class(members, ds, ds.class_names[c], rob.seed, rob.per_class);
    out.insert(out.end(), members.begin(), members.end());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace sfx::detail
