// Stage 1 of `sfx run`: the dataset. The project's own shapes are generated on first use (and
// again when the generator settings change); the class file is read and checked against the
// experiment before any model is loaded.
#include <fstream>
#include <map>

#include <boost/filesystem.hpp>

#include <sfx/core/files.hpp>
#include <sfx/core/text.hpp>
#include <sfx/synth/synth.hpp>
#include <sfx/version.hpp>

#include "stages.hpp"

namespace sfx::detail {

namespace fs = boost::filesystem;

namespace {

void generate_if_needed(const DatasetConfig& config, const RunLog& log) {
  if (config.generate != "synth") return;
  const std::string stamp = "synth per_class=" + std::to_string(config.generate_per_class) +
                            " seed=" + std::to_string(config.generate_seed) + " generator=" + SFX_VERSION_STRING;
  const fs::path stamp_file = fs::path(config.root) / ".sfx-synth";
  std::string existing;
  if (std::ifstream in(stamp_file.string()); in) std::getline(in, existing);
  if (existing == stamp && fs::exists(config.classes)) return;
  log.info("sfx: generating the built-in dataset into " + config.root);
  SynthOptions so;
  so.per_class = config.generate_per_class;
  so.seed = config.generate_seed;
  generate_dataset(config.root, so);
  write_file_atomic(stamp_file.string(), stamp + "\n");
}

// A class of one model (often a misspelt class name) is ranked but never scored as a query.
void warn_single_model_classes(const Dataset& ds, const RunLog& log) {
  std::vector<std::size_t> members(ds.class_names.size(), 0), example(ds.class_names.size(), 0);
  for (std::size_t i = 0; i < ds.models.size(); ++i)
    if (ds.models[i].label >= 0) {
      const auto c = static_cast<std::size_t>(ds.models[i].label);
      if (members[c]++ == 0) example[c] = i;
    }
  for (std::size_t c = 0; c < members.size(); ++c) {
    if (members[c] != 1) continue;
    std::vector<std::string> others;
    for (std::size_t k = 0; k < ds.class_names.size(); ++k)
      if (k != c && members[k] > 1) others.push_back(ds.class_names[k]);
    log.warn("sfx: warning: class '" + ds.class_names[c] + "' has a single model (" + ds.models[example[c]].name +
             "): it is ranked but not scored as a query" + did_you_mean(ds.class_names[c], others));
  }
}

}  // namespace

Dataset prepare_dataset(const Experiment& ex, const RunLog& log) {
  generate_if_needed(ex.dataset, log);
  Dataset ds = load_dataset(ex.dataset);
  check_experiment_dataset(ex, ds);
  log.info("sfx: " + std::to_string(ds.models.size()) + " models in " + std::to_string(ds.class_names.size()) +
           " classes, " + std::to_string(ex.descriptors.size()) + " descriptors");
  warn_single_model_classes(ds, log);
  return ds;
}

std::vector<std::vector<std::string>> identical_model_groups(const Dataset& ds,
                                                             const std::vector<std::string>& content_hash) {
  std::map<std::string, std::vector<std::string>> by_hash;
  for (std::size_t i = 0; i < ds.models.size() && i < content_hash.size(); ++i)
    if (!content_hash[i].empty()) by_hash[content_hash[i]].push_back(ds.models[i].name);
  std::vector<std::vector<std::string>> groups;
  for (auto& [hash, names] : by_hash)
    if (names.size() > 1) {
      std::sort(names.begin(), names.end());
      groups.push_back(names);
    }
  std::sort(groups.begin(), groups.end());
  return groups;
}

}  // namespace sfx::detail
