// Seeded samples of a dataset: the sweep's training models and the models that get robustness
// variants (sampling.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <sfx/experiment/dataset.hpp>
#include <sfx/experiment/experiment.hpp>

namespace sfx::detail {

// Keeps `k` of a class's members drawn with `seed` from the class's own generator (all if it has
// no more); sorts them by name first.
void draw_per_class(std::vector<std::size_t>& members, const Dataset& ds, const std::string& class_name,
                    std::uint64_t seed, std::size_t k);

// The sweep's training models among `candidates` (sorted; empty when no training set is given).
std::vector<std::size_t> pick_training(const SweepConfig& sweep, const Dataset& ds,
                                       const std::vector<std::size_t>& candidates);

// The models that get robustness variants.
std::vector<std::size_t> pick_variant_models(const RobustnessConfig& rob, const Dataset& ds);

}  // namespace sfx::detail
