// `sfx skeleton MESH --mapping NAME --out PREFIX`: look at one skeletal graph.
#include <filesystem>
#include <iostream>

#include <boost/program_options.hpp>

#include <sfx/experiment.hpp>
#include <sfx/mesh_io.hpp>
#include <sfx/registry.hpp>
#include <sfx/skeleton.hpp>

#include "commands.hpp"

namespace po = boost::program_options;

namespace sfx::cli {

int skeleton_command(const std::vector<std::string>& args) {
  po::options_description opts("sfx skeleton options");
  std::string mesh_path, mapping, out;
  int levels = 15;
  std::vector<std::string> params, preprocess, folders;
  opts.add_options()("plugin-path", po::value(&folders), "plugin folder")("preprocess", po::value(&preprocess), "step")("mesh", po::value(&mesh_path), "mesh file")("mapping", po::value(&mapping), "mapping plugin")(
      "levels", po::value(&levels), "levels")("param", po::value(&params), "name=value")("out", po::value(&out), "prefix");
  po::positional_options_description pos;
  pos.add("mesh", 1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(opts).positional(pos).run(), vm);
  po::notify(vm);
  if (mesh_path.empty() || mapping.empty() || out.empty()) {
    std::cerr << "sfx skeleton: needs MESH, --mapping NAME and --out PREFIX (try `sfx help skeleton`)\n";
    return 2;
  }
  if (levels < 1 || levels > 10000) {
    std::cerr << "sfx skeleton: --levels " << levels
              << " is out of range: give 1 to 10000 (as skeleton.levels in an experiment)\n";
    return 2;
  }
  PluginRegistry registry;
  load_plugins(registry, folders);
  const RegisteredPlugin& plugin = registry.get(PluginKind::mapping, mapping);
  std::vector<RawParam> raw;
  for (const auto& p : params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "sfx skeleton: --param expects name=value, found '" << p << "'\n";
      return 2;
    }
    RawParam rp;
    rp.name = p.substr(0, eq);
    rp.text = p.substr(eq + 1);
    raw.push_back(rp);
  }
  const Params resolved = resolve_params(plugin.descriptor.params, raw, mapping, {"--param", 0, 0});
  const auto steps = preprocess_steps_from(preprocess, "--preprocess");
  PreprocessReport report;
  // Also without steps, as in sfx run: a validation error then names the step that would fix it.
  TriangleMesh mesh = load_preprocessed(mesh_path, steps, {}, &report);
  print_preprocess_report(mesh_path, report);
  auto fn = make_mapping(plugin, resolved);
  ScalarField f = fn->evaluate(mesh);
  if (f.size() != mesh.vertex_count())
    throw PluginError("mapping plugin '" + mapping + "' returned " + std::to_string(f.size()) + " values for " +
                      std::to_string(mesh.vertex_count()) + " vertices");
  SkeletonSettings settings;
  settings.levels = levels;
  SkeletalGraph graph = build_skeletal_graph(mesh, f, settings);
  if (const auto folder = std::filesystem::path(out).parent_path(); !folder.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec)
      throw Error(folder.string() + ": cannot create the output folder (" + ec.message() + "); choose another --out");
  }
  write_skeleton_obj(graph, out + ".graph.obj");
  write_region_ply(mesh, f, graph, out + ".regions.ply");
  for (const auto& w : graph.warnings) std::cerr << "sfx: warning: " << w << "\n";
  std::cout << mesh_path << ": " << graph.node_count() << " nodes, " << graph.arc_count() << " arcs, "
            << independent_cycles(graph) << " cycles (" << graph.levels.size() << " levels, "
            << graph.refinement_rounds << " refinement rounds)\n"
            << "wrote " << out << ".graph.obj and " << out << ".regions.ply\n";
  return 0;
}

}  // namespace sfx::cli
