// `sfx skeleton MESH --mapping NAME --out PREFIX`: look at one skeletal graph.
#include <filesystem>
#include <iostream>

#include <boost/program_options.hpp>

#include <sfx/core/registry.hpp>
#include <sfx/experiment/experiment.hpp>
#include <sfx/graph/skeleton.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "commands.hpp"

namespace po = boost::program_options;

namespace sfx::cli {

namespace {

po::options_description skeleton_options() {
  po::options_description d;
  d.add_options()("mapping", po::value<std::string>()->value_name("NAME")->required(), "the mapping plugin")(
      "levels", po::value<int>()->value_name("N")->default_value(15),
      "levels of the skeletal graph, 1 to 10000 (as skeleton.levels in an experiment)")(
      "param", po::value<std::vector<std::string>>()->value_name("name=value")->composing(),
      "a parameter of the mapping plugin")(
      "preprocess", po::value<std::vector<std::string>>()->value_name("STEP[:name=value,...]")->composing(),
      "a repair step applied before (`sfx help preprocess-steps`)")(
      "plugin-path", po::value<std::vector<std::string>>()->value_name("DIR")->composing(),
      "also load the plugins in this folder")("out", po::value<std::string>()->value_name("PREFIX")->required(),
                                              "where to write the two files");
  return d;
}

int run(const po::variables_map& vm) {
  const std::string mesh_path = option_value<std::string>(vm, "mesh");
  const std::string mapping = option_value<std::string>(vm, "mapping");
  const std::string out = option_value<std::string>(vm, "out");
  const int levels = option_value<int>(vm, "levels");
  const auto params = option_value<std::vector<std::string>>(vm, "param");
  const auto preprocess = option_value<std::vector<std::string>>(vm, "preprocess");
  const auto folders = option_value<std::vector<std::string>>(vm, "plugin-path");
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
            << independent_cycles(graph) << " cycles (" << graph.levels.size() << " levels, " << graph.refinement_rounds
            << " refinement rounds)\n"
            << "wrote " << out << ".graph.obj and " << out << ".regions.ply\n";
  return 0;
}

}  // namespace

Command skeleton_command() {
  return {"skeleton",
          "write a mesh's skeletal graph (OBJ) and its regions (PLY)",
          "  Writes PREFIX.graph.obj (nodes at region barycenters, one line per arc, plus the contours) and\n"
          "  PREFIX.regions.ply (the mesh coloured by region), to open in any mesh viewer.\n",
          {{"mesh", "MESH", "the mesh file (.off, .obj, .ply, .stl, optionally .gz)"}},
          skeleton_options,
          run};
}

}  // namespace sfx::cli
