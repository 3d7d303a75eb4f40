// `sfx run`: the driver over the stages of stages.hpp. Each stage is a pure function of its
// inputs and parameters; this file only orders them, times them and gathers their results.
#include <sfx/run/pipeline.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>

#include <tbb/info.h>
#include <boost/filesystem.hpp>

#include <sfx/cache/cache.hpp>

#include "outputs.hpp"
#include "stages.hpp"

namespace sfx {

namespace fs = boost::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// TBB staffs no more threads than cores (warning about the rest) and its arena shutdown crashed at
// -j 70000: more than the cores is taken as all of them.
RunOptions checked_options(const RunOptions& requested) {
  if (requested.threads < 0)
    throw ConfigError("run: threads = " + std::to_string(requested.threads) +
                      ", expected 0 (all cores) or a positive count");
  RunOptions options = requested;
  options.threads = std::min(options.threads, tbb::info::default_concurrency());
  return options;
}

void prepare_output_folder(const std::string& dir, const detail::RunLog& log) {
  boost::system::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw ConfigError(dir + ": the output folder is an existing file; choose another output.dir (or --out)");
  fs::create_directories(dir, ec);
  if (ec)
    throw Error(dir + ": cannot create the output folder (" + ec.message() +
                "); choose a writable output.dir (or --out)");
  if (const std::size_t stale = remove_stale_temporaries(dir))
    log.info("sfx: removed " + std::to_string(stale) + " unfinished output file(s) of an interrupted run");
}

// Identical files are legal (a benchmark may hold duplicates) but surprising: they find each other
// at distance 0, and on a cold run the second one's size functions come from the cache.
void warn_identical(const std::vector<std::vector<std::string>>& groups, const detail::RunLog& log) {
  for (const auto& names : groups) {
    std::string list;
    for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
    log.warn("sfx: warning: " + std::to_string(names.size()) + " models have identical files (" + list +
             "): they are at distance 0 from each other, and their size functions are computed once (so a cold "
             "run counts some as cached); remove the copies unless the collection means to hold them");
  }
}

void take_counts(const detail::ItemResults& items, RunResult& r) {
  r.cached = items.cached;
  r.computed = items.computed;
  r.graphs_cached = items.graphs_cached;
  r.graphs_built = items.graphs_built;
  r.fields_cached = items.fields_cached;
  r.fields_computed = items.fields_computed;
}

void log_counts(const RunResult& r, const detail::RunLog& log) {
  log.info("sfx: size functions: " + std::to_string(r.cached) + " cached, " + std::to_string(r.computed) +
           " computed; skeletal graphs: " + std::to_string(r.graphs_cached) + " cached, " +
           std::to_string(r.graphs_built) + " built; mapping fields: " + std::to_string(r.fields_cached) + " cached, " +
           std::to_string(r.fields_computed) + " computed");
}

}  // namespace

RunResult run_experiment(const Experiment& ex, const PluginRegistry& registry, const RunOptions& requested) {
  (void)registry;  // instances were resolved against it
  const RunOptions options = checked_options(requested);
  const detail::RunLog log{options.log ? options.log : [](const std::string& s) { std::cerr << s << "\n"; },
                           options.quiet};
  const auto t_start = Clock::now();
  RunResult r;
  r.out_dir = options.out_dir.empty() ? ex.output.dir : options.out_dir;

  auto t = Clock::now();
  r.dataset = detail::prepare_dataset(ex, log);
  r.stage_seconds["dataset"] = seconds_since(t);
  const Dataset& ds = r.dataset;
  const detail::RunPlan plan = detail::make_plan(ex, ds);
  prepare_output_folder(r.out_dir, log);
  std::unique_ptr<DescriptorCache> cache;
  if (options.use_cache)
    cache = std::make_unique<DescriptorCache>((fs::path(r.out_dir) / "cache.sqlite").string(), log.sink);

  t = Clock::now();
  detail::ItemResults items = detail::compute_descriptors(ex, ds, plan, cache.get(), options, log);
  r.stage_seconds["descriptors"] = seconds_since(t);
  r.preprocess.assign(items.reports.begin(), items.reports.begin() + static_cast<std::ptrdiff_t>(ds.models.size()));
  r.failures = items.failures;
  take_counts(items, r);
  if (options.strict && !r.failures.empty()) {
    r.exit_code = 1;
    return r;
  }
  r.identical_models = detail::identical_model_groups(ds, items.content_hash);
  warn_identical(r.identical_models, log);
  log_counts(r, log);

  t = Clock::now();
  detail::EvaluatedDescriptors evaluated =
      detail::evaluate_descriptors(ex, ds, plan, items, cache.get(), options.threads, log);
  r.descriptors = std::move(evaluated.descriptors);
  r.skipped = std::move(evaluated.skipped);
  r.stage_seconds["distances"] = seconds_since(t) - evaluated.evaluation_seconds;
  r.stage_seconds["evaluation"] = evaluated.evaluation_seconds;

  t = Clock::now();
  if (ex.sweep.enabled) r.sweep = detail::run_sweep(ex, ds, r.descriptors);
  r.stage_seconds["sweep"] = seconds_since(t);

  t = Clock::now();
  detail::FusedDescriptors fused = detail::run_fusions(ex, ds, r.descriptors, r.sweep, options.threads, log);
  r.fusions = std::move(fused.fusions);
  r.stage_seconds["fusion"] = seconds_since(t);

  t = Clock::now();
  r.robustness = detail::run_robustness(ex, ds, plan, items, r.descriptors, options.threads);
  r.stage_seconds["robustness"] = seconds_since(t);

  t = Clock::now();
  // Fused descriptors are reported like the others, after them (robustness ran on size functions).
  for (auto& d : fused.descriptors) r.descriptors.push_back(std::move(d));
  r.descriptors.erase(std::remove_if(r.descriptors.begin(), r.descriptors.end(),
                                     [](const DescriptorResult& d) { return !d.evaluated; }),
                      r.descriptors.end());
  r.exit_code = r.failures.empty() && r.skipped.empty() ? 0 : 3;
  r.stage_seconds["total"] = seconds_since(t_start);
  if (const std::size_t removed = detail::write_outputs(ex, r, items.graph_info, options.threads))
    log.info("sfx: removed " + std::to_string(removed) +
             " output file(s) of an earlier run that this run does not produce");
  r.stage_seconds["outputs"] = seconds_since(t);
  log.info("sfx: results in " + r.out_dir);
  return r;
}

}  // namespace sfx
