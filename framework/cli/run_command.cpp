// `sfx run EXPERIMENT.yaml`.
#include <algorithm>
#include <iostream>

#include <boost/program_options.hpp>

#include <sfx/experiment.hpp>
#include <sfx/degrade.hpp>
#include <sfx/metrics.hpp>
#include <sfx/pipeline.hpp>
#include <sfx/preprocess.hpp>
#include <sfx/registry.hpp>
#include <sfx/text.hpp>

#include "commands.hpp"

namespace po = boost::program_options;

namespace sfx::cli {

std::string command_help(const std::string& command) {
  if (command == "run")
    return "usage: sfx run EXPERIMENT.yaml [-j N] [--out DIR] [--quiet] [--strict] [--no-cache]\n"
           "  Runs the experiment: per model the mapping functions, skeletal graphs, measuring functions and\n"
           "  size functions (cached in OUT/cache.sqlite), the distance matrices, the retrieval evaluation,\n"
           "  the sweep, and writes results.json, CSV tables, matrices, diagrams and report.html into OUT.\n"
           "  -j N        worker threads (default: all cores)\n"
           "  --out DIR   output folder (default: output.dir of the file, else results/<name> beside it)\n"
           "  --quiet     no progress output\n"
           "  --strict    stop at the first model that fails (exit 1) instead of reporting it (exit 3)\n"
           "  --no-cache  neither read nor write the descriptor cache\n"
           "exit status: 0 success, 1 failure, 2 configuration error, 3 finished with failed models or descriptors\n";
  if (command == "plugins")
    return "usage: sfx plugins [--kind mapping|measuring|distance|descriptor] [--json] [--doc]\n"
           "                   [--plugin-path DIR]... [--experiment EXPERIMENT.yaml]\n"
           "  Lists the plugins found in the built-in plugin folder and in $SFX_PLUGIN_PATH (colon-separated),\n"
           "  then in each --plugin-path folder and in the experiment's plugin_paths (as `sfx run` loads\n"
           "  them), with version, library file and every parameter (type, default, range or choices, doc).\n";
  if (command == "skeleton")
    return "usage: sfx skeleton MESH --mapping NAME [--levels N] [--param name=value]...\n"
           "                    [--preprocess STEP[:name=value,...]]... [--plugin-path DIR]... --out PREFIX\n"
           "  Writes PREFIX.graph.obj (nodes at region barycenters, one line per arc, plus the contours) and\n"
           "  PREFIX.regions.ply (the mesh coloured by region), to open in any mesh viewer.\n";
  if (command == "preprocess")
    return "usage: sfx preprocess MESH --step NAME[:name=value,...]... --out FILE [--keep-scale]\n"
           "  Applies the steps in order (as a `preprocess:` block of an experiment would), validates the result\n"
           "  as a closed 2-manifold, writes it (.off or .ply; normalized into the unit sphere unless\n"
           "  --keep-scale) and prints what every step changed. MESH may be a point cloud (.xyz/.pwn, PLY with\n"
           "  normals) when the first step is from-points. Steps: from-points, orient (alias from-soup), stitch,\n"
           "  fill-holes, components, remesh, simplify; `sfx help preprocess-steps` lists their parameters.\n";
  if (command == "preprocess-steps") {
    // One parameter: name (type, default, range or choices)  doc
    auto describe = [](const ParamSpec& p) {
      std::string line = "      " + p.name + " (" + to_string(p.type) + ", default " + format_param_value(p.default_value);
      if (p.min || p.max) line += ", range " + format_param_range(p);
      if (!p.choices.empty()) line += ", one of " + join_alternatives(p.choices, ", ");
      return line + ")  " + p.doc + "\n";
    };
    std::string out = "preprocess steps (use in `preprocess:` lists, --preprocess and --step):\n";
    for (const auto& st : preprocess_steps()) {
      out += "  " + st.name + "  " + st.doc + "\n";
      for (const auto& p : st.schema) out += describe(p);
    }
    out += "degrade steps (use in robustness variants):\n";
    for (const auto& st : degrade_steps()) {
      out += "  " + st.name + "  " + st.doc + "\n";
      for (const auto& p : st.schema) out += describe(p);
    }
    return out;
  }
  if (command == "diagram")
    return "usage: sfx diagram FILE [--to text|exact|compact|compact-exact] [--out FILE] [--info]\n"
           "  Reads a size function, as diagram text (`birth death` per line, `inf` for cornerlines; what\n"
           "  output.diagrams writes, GUDHI and Hera read) or as an .sfxd binary descriptor (output.binary_diagrams),\n"
           "  and prints it as text, or writes it to --out in the form --to names:\n"
           "    exact          binary version 1, binary64, lossless (20 bytes per cornerpoint)\n"
           "    compact-exact  binary version 2, binary64, lossless (17 bytes per cornerpoint)\n"
           "    compact        binary version 2, binary32 (9 bytes per cornerpoint); every value rounded to the\n"
           "                   nearest float, so no point moves more than 2^-24 of the largest value\n"
           "  --info prints the form found, the counts, the sizes of both binary forms and that bound.\n";
  if (command == "synth")
    return "usage: sfx synth --out DIR [--per-class N] [--seed S] [--faces F]\n"
           "  Generates closed 2-manifold meshes in classes (biped, fourleg, cup, glasses, teddy, part) with\n"
           "  intra-class variation and random similarity transforms, plus DIR/classes.csv. Deterministic for a seed.\n"
           "  --per-class N  models per class, 1 to 1000 (default 6)\n"
           "  --faces F      faces per model, 1000 to 1000000 (default 4000)\n";
  if (command == "help") return "usage: sfx help [COMMAND]\n";
  return "";
}

int run_command(const std::vector<std::string>& args) {
  po::options_description opts("sfx run options");
  std::string file, out;
  int threads = 0;
  opts.add_options()("experiment", po::value(&file), "experiment file")("jobs,j", po::value(&threads), "threads")(
      "out", po::value(&out), "output folder")("quiet", "no progress")("strict", "fail fast")("no-cache", "no cache");
  po::positional_options_description pos;
  pos.add("experiment", 1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(opts).positional(pos).run(), vm);
  po::notify(vm);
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
      std::cerr << "  " << f.model << " [" << f.stage << (f.what.empty() ? "" : ", " + f.what) << "]: " << f.message << "\n";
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

}  // namespace sfx::cli
