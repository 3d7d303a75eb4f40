// Preprocess / degrade step lists of an experiment: checked against the built-in step catalogues
// (the same schema machinery as plugin parameters) and converted for the mesh stages.
#pragma once

#include <vector>

#include <sfx/experiment/experiment.hpp>
#include <sfx/preprocess/degrade.hpp>
#include <sfx/preprocess/preprocess.hpp>

namespace sfx::detail {

enum class StepKind { preprocess, degrade };

// Fills StepConfig::params; throws ConfigError at the step's file:line:column for an unknown step
// (with "did you mean") or a bad parameter.
void resolve_steps(std::vector<StepConfig>& steps, StepKind kind);

std::vector<PreprocessStep> preprocess_steps_of(const std::vector<StepConfig>& steps);
std::vector<DegradeStep> degrade_steps_of(const std::vector<StepConfig>& steps);

}  // namespace sfx::detail
