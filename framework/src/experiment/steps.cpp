#include "steps.hpp"

#include <sfx/core/text.hpp>
#include <sfx/error.hpp>

namespace sfx::detail {

void resolve_steps(std::vector<StepConfig>& steps, StepKind kind) {
  const bool pre = kind == StepKind::preprocess;
  for (auto& step : steps) {
    const std::vector<ParamSpec>* schema = nullptr;
    if (pre) {
      if (const auto* info = find_preprocess_step(step.name)) schema = &info->schema;
    } else {
      if (const auto* info = find_degrade_step(step.name)) schema = &info->schema;
    }
    if (!schema) {
      std::vector<std::string> known;
      if (pre) {
        for (const auto& s : preprocess_steps()) known.push_back(s.name);
        known.push_back("from-soup");
      } else {
        for (const auto& s : degrade_steps()) known.push_back(s.name);
      }
      std::string msg =
          step.where.str() + ": unknown " + (pre ? "preprocess" : "degrade") + " step '" + step.name + "'";
      msg += did_you_mean(step.name, known);
      msg += " (steps: " + join_alternatives(known, ", ") + ")";
      throw ConfigError(msg);
    }
    if (pre && step.name == "from-points" && &step != &steps.front())
      throw ConfigError(step.where.str() +
                        ": preprocess step 'from-points' must come first: it turns a point cloud "
                        "into a mesh, and the steps after it repair that mesh");
    step.params =
        resolve_params_of(*schema, step.raw_params,
                          std::string(pre ? "preprocess" : "degrade") + " step '" + step.name + "'", step.where);
    // What the schema's per-parameter ranges cannot say, checked here rather than once per model.
    if (!pre && step.name == "sample-points" && &step != &steps.back())
      throw ConfigError(step.where.str() +
                        ": degrade step 'sample-points' must be the last: it leaves a point "
                        "cloud, with no faces for the steps after it (repair it with a preprocess step instead)");
    if (!pre && step.name == "punch-holes" && step.params.get_real("min_radius") > step.params.get_real("max_radius"))
      throw ConfigError(step.where.str() + ": degrade step 'punch-holes': min_radius " +
                        format_param_value(step.params.get_real("min_radius")) + " is above max_radius " +
                        format_param_value(step.params.get_real("max_radius")) +
                        "; the radii spread over [min_radius, max_radius]");
  }
}

std::vector<PreprocessStep> preprocess_steps_of(const std::vector<StepConfig>& steps) {
  std::vector<PreprocessStep> out;
  for (const auto& s : steps) out.push_back({s.name, s.params});
  return out;
}

std::vector<DegradeStep> degrade_steps_of(const std::vector<StepConfig>& steps) {
  std::vector<DegradeStep> out;
  for (const auto& s : steps) out.push_back({s.name, s.params});
  return out;
}

}  // namespace sfx::detail

namespace sfx {

StepConfig parse_preprocess_option(const std::string& text, const std::string& option) {
  StepConfig step;
  step.where = {option + " " + text, 0, 0};
  const auto colon = text.find(':');
  step.name = text.substr(0, colon);
  if (step.name.empty()) throw ConfigError(option + " '" + text + "': expected name or name:param=value,...");
  if (colon != std::string::npos) {
    std::string rest = text.substr(colon + 1);
    std::size_t start = 0;
    while (start <= rest.size()) {
      const auto comma = rest.find(',', start);
      const std::string item = rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const auto eq = item.find('=');
      if (eq == std::string::npos || eq == 0)
        throw ConfigError(option + " '" + text + "': expected param=value, found '" + item + "'");
      RawParam rp;
      rp.name = item.substr(0, eq);
      rp.text = item.substr(eq + 1);
      step.raw_params.push_back(rp);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  std::vector<StepConfig> one{step};
  detail::resolve_steps(one, detail::StepKind::preprocess);
  return one.front();
}

}  // namespace sfx
