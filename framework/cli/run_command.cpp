// `sfx run EXPERIMENT.yaml`.
#include <algorithm>
#include <iostream>

#include <boost/program_options.hpp>

#include <sfx/core/registry.hpp>
#include <sfx/core/text.hpp>
#include <sfx/experiment/experiment.hpp>
#include <sfx/preprocess/preprocess.hpp>
#include <sfx/retrieval/metrics.hpp>
#include <sfx/run/pipeline.hpp>

#include "commands.hpp"

namespace po = boost::program_options;

namespace sfx::cli {

namespace {

po::options_description run_options() {
  po::options_description d;
  d.add_options()("jobs,j", po::value<int>()->value_name("N")->default_value(0), "worker threads (0: all cores)")(
      "out", po::value<std::string>()->value_name("DIR"),
      "output folder (default: output.dir of the file, else results/<name> beside it)")("quiet", "no progress output")(
      "strict", "stop at the first model that fails (exit 1) instead of reporting it (exit 3)")(
      "no-cache", "neither read nor write the descriptor cache");
  return d;
}

int run(const po::variables_map& vm) {
  const std::string file = option_value<std::string>(vm, "experiment");
  const std::string out = option_value<std::string>(vm, "out");
  const int threads = option_value<int>(vm, "jobs");
  if (file.empty()) {
    std::cerr << "sfx run: missing EXPERIMENT.yaml (try `sfx help run`)\n";
    return 2;
  }
  if (vm.count("out") && out.empty()) {
    std::cerr << "sfx run: --out needs a folder (an empty one would fall back to output.dir unnoticed)\n";
    return 2;
  }
  if (threads < 0) {
    std::cerr << "sfx run: -j must be ≥ 1 (or 0 for all cores)\n";
    return 2;
  }

  PluginRegistry registry;
  registry.load_default_paths();
  Experiment ex = parse_experiment(file);
  // The loader's warnings come first, also when the experiment is then refused: a library that
  // failed to load, or a second plugin of the same name, is often why a name or parameter is wrong.
  try {
    resolve_experiment(ex, registry);
  } catch (const ConfigError&) {
    for (const auto& p : registry.problems()) std::cerr << "sfx: warning: " << p.message << "\n";
    throw;
  }
  for (const auto& p : registry.problems()) std::cerr << "sfx: warning: " << p.message << "\n";

  RunOptions options;
  options.threads = threads;
  options.out_dir = out;
  options.quiet = vm.count("quiet") > 0;
  options.strict = vm.count("strict") > 0;
  options.use_cache = vm.count("no-cache") == 0;
  RunResult result = run_experiment(ex, registry, options);
  if (!result.failures.empty()) {
    std::cerr << "sfx: " << result.failures.size() << " model failure(s):\n";
    for (const auto& f : result.failures)
      std::cerr << "  " << f.model << " [" << f.stage << (f.what.empty() ? "" : ", " + f.what) << "]: " << f.message
                << "\n";
  }
  if (!result.skipped.empty()) {
    std::cerr << "sfx: " << result.skipped.size() << " descriptor(s) left out of the results:\n";
    for (const auto& d : result.skipped) std::cerr << "  " << d.descriptor << ": " << d.reason << "\n";
  }
  if (!options.quiet && result.exit_code != 1) {
    std::cout << "descriptor                          models  PR-area     NN     FT     ST      E    DCG\n";
    for (const auto& d : result.descriptors) {
      char line[256];
      std::snprintf(line, sizeof line, "%-34s %7zu  %7.4f %6.3f %6.3f %6.3f %6.3f %6.3f\n", d.descriptor.id().c_str(),
                    d.models.size(), d.metrics.pr_area, d.metrics.nn, d.metrics.first_tier, d.metrics.second_tier,
                    d.metrics.e_measure, d.metrics.dcg);
      std::cout << line;
    }
    if (result.sweep.enabled && !result.sweep.ranking.empty()) {
      const auto& best = result.sweep.ranking.front();
      const std::size_t ties = result.sweep.selection_ties;
      std::cout << "sweep: selected " << best.descriptor << " (training " << result.sweep.criterion << " "
                << best.training_score
                << (metric_named(result.sweep.criterion).lower_is_better ? ", lower is better" : "")
                << (ties > 0 ? ", tied with " + std::to_string(ties) + " more: the first in experiment order"
                             : std::string())
                << "; test PR area " << best.test.pr_area << ")\n";
    }
    for (const auto& f : result.fusions) {
      std::cout << "fusion: " << f.id << " of " << f.members.size() << " descriptors, weights " << f.weights_chosen;
      if (f.tested) std::cout << "; test PR area " << f.test.pr_area << ", FT " << f.test.first_tier;
      std::cout << "\n";
    }
    std::cout << "results: " << result.out_dir << "/results.json"
              << (ex.output.report ? ", report: " + result.out_dir + "/report.html" : std::string()) << "\n";
  }
  return result.exit_code;
}

}  // namespace

Command run_command() {
  return {"run",
          "run an experiment: descriptors, distances, evaluation, sweep, report",
          "  Runs the experiment: per model the mapping functions, skeletal graphs, measuring functions and\n"
          "  size functions (cached in OUT/cache.sqlite), the distance matrices, the retrieval evaluation,\n"
          "  the sweep, and writes results.json, CSV tables, matrices, diagrams and report.html into OUT.\n"
          "  exit status: 0 success, 1 failure, 2 configuration error, 3 finished with failed models or\n"
          "  descriptors\n",
          {{"experiment", "EXPERIMENT.yaml", "the experiment file"}},
          run_options,
          run};
}

}  // namespace sfx::cli
