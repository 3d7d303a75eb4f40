// results.json: the record of a run (schema sfx-results/1), also the input of the HTML report.
#include <cmath>

#include <boost/filesystem.hpp>

#include <sfx/core/registry.hpp>
#include <sfx/persistence/diagram_io.hpp>
#include <sfx/retrieval/metrics.hpp>
#include <sfx/version.hpp>

#include "outputs.hpp"

namespace sfx::detail {

namespace fs = boost::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

// JSON has no infinity: +inf distances are written as null with a note in the schema.
ojson number(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }
ojson or_null(const std::string& s) { return s.empty() ? ojson(nullptr) : ojson(s); }

ojson scores_json(const RetrievalScores& s) {
  ojson j;
  j["queries"] = s.queries;
  j["skipped"] = s.skipped;
  for (const Metric& m : retrieval_metrics()) j[m.name] = number(m.value(s));
  j["precision_11"] = s.precision_11;
  ojson curve = ojson::array();
  for (const auto& [rec, prec] : s.pr_curve) curve.push_back({rec, prec});
  j["pr_curve"] = curve;
  ojson rec = ojson::array();
  for (std::size_t k = 0; k < s.recall_at_ranks.size(); ++k) rec.push_back({s.recall_at_ranks[k], s.recall_at[k]});
  j["recall_at"] = rec;
  return j;
}

ojson metrics_json(const RetrievalMetrics& m, const Dataset& ds) {
  ojson j = scores_json(m);
  ojson per = ojson::object();
  for (std::size_t c = 0; c < m.per_class.size() && c < ds.class_names.size(); ++c)
    if (m.per_class[c].queries) per[ds.class_names[c]] = scores_json(m.per_class[c]);
  j["per_class"] = per;
  return j;
}

ojson instance_json(const PluginInstance& inst) {
  ojson params = ojson::object();
  for (const auto& [k, v] : inst.params.values()) params[k] = std::visit([](const auto& x) { return ojson(x); }, v);
  return {{"id", inst.id},
          {"kind", to_string(inst.kind)},
          {"plugin", inst.plugin},
          {"version", inst.resolved->descriptor.version},
          {"library", fs::path(inst.resolved->library_path).filename().string()},
          // The full path and the library's own version: which build of a plugin made these numbers.
          {"library_path", inst.resolved->library_path.rfind('<', 0) == 0
                               ? inst.resolved->library_path  // "<static>": linked in
                               : fs::absolute(inst.resolved->library_path).lexically_normal().string()},
          {"library_version", inst.resolved->library_version},
          {"params", params}};
}

ojson report_json(const PreprocessReport& report) {
  ojson steps = ojson::array();
  for (const auto& st : report.steps) {
    ojson changes = ojson::object();
    for (const auto& [k, v] : st.changes) changes[k] = number(v);
    steps.push_back({{"step", st.step}, {"changes", changes}, {"notes", st.notes}});
  }
  return steps;
}

ojson steps_json(const std::vector<StepConfig>& steps) {
  ojson out = ojson::array();
  for (const auto& st : steps) {
    ojson params = ojson::object();
    for (const auto& [k, v] : st.params.values()) params[k] = std::visit([](const auto& x) { return ojson(x); }, v);
    out.push_back({{"step", st.name}, {"params", params}});
  }
  return out;
}

ojson plugins_json(const Experiment& ex) {
  ojson plugins = ojson::array();
  for (const auto* pool : {&ex.mappings, &ex.measurings, &ex.distances, &ex.shapes})
    for (const auto& inst : *pool) plugins.push_back(instance_json(inst));

  return plugins;
}

ojson dataset_json(const Experiment& ex, const RunResult& r,
                   const std::vector<std::vector<nlohmann::json>>& graph_info) {
  const Dataset& ds = r.dataset;
  ojson models = ojson::array();
  for (std::size_t i = 0; i < ds.models.size(); ++i) {
    const auto& m = ds.models[i];
    ojson mj = {{"name", m.name}, {"class", m.label >= 0 ? ojson(ds.class_names[m.label]) : ojson(nullptr)}};
    if (!m.source_class.empty()) mj["distractor_of"] = m.source_class;  // its class in the class file
    ojson graphs = ojson::object();
    for (std::size_t g = 0; g < ex.mappings.size(); ++g)
      if (i < graph_info.size() && !graph_info[i][g].is_null()) graphs[ex.mappings[g].id] = graph_info[i][g];
    mj["graphs"] = graphs;
    if (i < r.preprocess.size() && !r.preprocess[i].steps.empty()) mj["preprocess"] = report_json(r.preprocess[i]);
    models.push_back(mj);
  }
  return {{"root", ds.root},
          {"classes", ds.class_names},
          {"models", models},
          {"identical_models", r.identical_models}};  // groups of byte-identical files
}

// Failures and the descriptors they left out.
void failures_json(const RunResult& r, ojson& j) {
  ojson failures = ojson::array();
  for (const auto& f : r.failures)
    failures.push_back({{"model", f.model},
                        {"stage", f.stage},
                        {"instance", or_null(f.instance)},
                        {"plugin", or_null(f.plugin)},
                        {"mapping", or_null(f.mapping)},
                        {"message", f.message}});
  j["failures"] = failures;
  ojson skipped = ojson::array();
  for (const auto& d : r.skipped)
    skipped.push_back({{"descriptor", d.descriptor}, {"models", d.models}, {"reason", d.reason}});
  j["skipped_descriptors"] = skipped;
}

ojson descriptors_json(const RunResult& r) {
  const Dataset& ds = r.dataset;
  ojson descriptors = ojson::array();
  for (const auto& d : r.descriptors) {
    std::size_t points = 0, lines = 0, bytes = 0, max_bytes = 0, compact = 0, max_compact = 0;
    for (const auto& sf : d.size_functions) {
      for (const auto& p : sf.cornerpoints) points += p.multiplicity;
      for (const auto& l : sf.cornerlines) lines += l.multiplicity;
      const std::size_t exact_size = encode_size_function(sf).size();
      const std::size_t compact_size = encode_size_function(sf, DescriptorEncoding::compact_single).size();
      bytes += exact_size;
      compact += compact_size;
      max_bytes = std::max(max_bytes, exact_size);
      max_compact = std::max(max_compact, compact_size);
    }
    const double nm = d.size_functions.empty() ? 1.0 : static_cast<double>(d.size_functions.size());
    descriptors.push_back({{"id", d.descriptor.id()},
                           {"kind", d.descriptor.kind()},
                           {"mapping", or_null(d.descriptor.mapping)},
                           {"measuring", or_null(d.descriptor.measuring)},
                           {"distance", or_null(d.descriptor.distance)},
                           {"models", d.models.size()},
                           {"mean_cornerpoints", points / nm},
                           {"mean_cornerlines", lines / nm},
                           {"mean_descriptor_bytes", bytes / nm},
                           {"max_descriptor_bytes", max_bytes},
                           {"mean_compact_descriptor_bytes", compact / nm},
                           {"max_compact_descriptor_bytes", max_compact},
                           {"metrics", metrics_json(d.metrics, ds)}});
  }
  return descriptors;
}

ojson sweep_json(const Experiment& ex, const RunResult& r) {
  const Dataset& ds = r.dataset;
  const auto& sw = r.sweep;
  ojson sj;
  sj["criterion"] = sw.criterion;
  sj["criterion_better"] = metric_named(sw.criterion).lower_is_better ? "lower" : "higher";
  sj["held_out"] = sw.held_out;  // false: no training set was given, both sets are every model
  auto names = [&](const std::vector<std::size_t>& idx) {
    std::vector<std::string> out;
    for (auto i : idx) out.push_back(ds.models[i].name);
    return out;
  };
  sj["training_models"] = names(sw.training_models);
  sj["test_models"] = sw.test_models.size();
  sj["top_k"] = ex.sweep.top_k;  // ranking entries beyond it have "test": null
  ojson ranking = ojson::array();
  for (std::size_t k = 0; k < sw.ranking.size(); ++k)
    ranking.push_back({{"rank", k + 1},
                       {"descriptor", sw.ranking[k].descriptor},
                       {"training_score", number(sw.ranking[k].training_score)},
                       {"training", scores_json(sw.ranking[k].training)},
                       {"test", sw.ranking[k].tested ? scores_json(sw.ranking[k].test) : ojson(nullptr)}});
  sj["ranking"] = ranking;
  if (!sw.ranking.empty()) {
    sj["selected"] = sw.ranking.front().descriptor;
    // The descriptors with exactly the selected one's training score: the first in experiment
    // order was taken.
    std::vector<std::string> tied;
    for (std::size_t k = 1; k <= sw.selection_ties; ++k) tied.push_back(sw.ranking[k].descriptor);
    sj["selected_tied_with"] = tied;
  }
  return sj;
}

ojson fusions_json(const RunResult& r) {
  ojson out = ojson::array();
  for (const auto& f : r.fusions) {
    ojson fj = {{"id", f.id},
                {"members", f.members},
                {"weights", f.weights},
                {"normalize", f.normalize},
                {"weighting", f.weighting},
                {"weights_chosen", f.weights_chosen}};
    fj["training"] = f.tested ? scores_json(f.training) : ojson(nullptr);
    fj["test"] = f.tested ? scores_json(f.test) : ojson(nullptr);
    out.push_back(fj);
  }
  return out;
}

ojson variants_json(const Experiment& ex, const RunResult& r) {
  const Dataset& ds = r.dataset;
  const auto& rr = r.robustness;
  ojson variants = ojson::array();
  for (std::size_t v = 0; v < rr.variants.size(); ++v) {
    const auto& vc = ex.robustness.variants[v];
    ojson vmodels = ojson::array();
    for (const auto& vm : rr.variant_models[v]) {
      ojson mj = {{"name", ds.models[vm.model].name}, {"ok", vm.ok}};
      if (!vm.repair.steps.empty()) mj["repair"] = report_json(vm.repair);
      vmodels.push_back(mj);
    }
    variants.push_back({{"name", vc.name},
                        {"degrade", steps_json(vc.degrade)},
                        {"preprocess", steps_json(vc.preprocess)},
                        {"models", vmodels}});
  }
  return variants;
}

ojson robustness_json(const Experiment& ex, const RunResult& r) {
  const Dataset& ds = r.dataset;
  const auto& rr = r.robustness;
  ojson entries = ojson::array();
  for (const auto& e : rr.entries) {
    ojson per_model = ojson::array();
    for (const auto& m : e.models)
      per_model.push_back({{"name", ds.models[m.model].name},
                           {"to_original", number(m.to_original)},
                           {"original_nearest_same_class", number(m.nearest_same)},
                           {"original_nearest_other_class", number(m.nearest_other)},
                           {"original_rank", m.original_rank}});
    // No copy scored (every copy failed, or its class did): no scores, rather than zeros.
    const bool scored = !e.models.empty();
    entries.push_back({{"variant", e.variant},
                       {"descriptor", e.descriptor},
                       {"queries", e.models.size()},
                       {"identified", scored ? number(e.identified) : ojson(nullptr)},
                       {"closer_than_class", scored ? number(e.closer_than_class) : ojson(nullptr)},
                       {"mean_original_rank", scored ? number(e.mean_original_rank) : ojson(nullptr)},
                       {"degraded", scored ? scores_json(e.degraded) : ojson(nullptr)},
                       {"clean", scored ? scores_json(e.clean) : ojson(nullptr)},
                       {"models", per_model}});
  }
  return {{"variants", variants_json(ex, r)}, {"entries", entries}};
}
}  // namespace

ojson results_json(const Experiment& ex, const RunResult& r,
                   const std::vector<std::vector<nlohmann::json>>& graph_info) {
  ojson j;
  j["sfx_version"] = SFX_VERSION_STRING;
  j["schema"] = "sfx-results/1";
  j["experiment"] = {{"name", ex.name}, {"file", ex.path}, {"skeleton", ex.skeleton.canonical()}};
  j["plugins"] = plugins_json(ex);
  j["dataset"] = dataset_json(ex, r, graph_info);
  failures_json(r, j);
  j["descriptors"] = descriptors_json(r);
  if (r.sweep.enabled) j["sweep"] = sweep_json(ex, r);
  j["fusions"] = fusions_json(r);  // their metrics are under "descriptors", like every descriptor's
  if (!ex.preprocess.empty()) j["preprocess"] = steps_json(ex.preprocess);
  if (r.robustness.enabled) j["robustness"] = robustness_json(ex, r);
  j["cache"] = {{"cached", r.cached},
                {"computed", r.computed},
                {"graphs_cached", r.graphs_cached},
                {"graphs_built", r.graphs_built},
                {"fields_cached", r.fields_cached},
                {"fields_computed", r.fields_computed}};
  ojson timings = ojson::object();
  for (const auto& [k, v] : r.stage_seconds) timings[k] = v;
  j["timings"] = timings;  // the only part that differs between identical runs
  return j;
}

}  // namespace sfx::detail
