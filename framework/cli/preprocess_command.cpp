// `sfx preprocess MESH --step NAME[:k=v,...]... --out FILE`: repair one mesh the way a
// `preprocess:` block would, write it, and say what every step changed.
#include <iostream>

#include <boost/program_options.hpp>

#include <sfx/experiment/experiment.hpp>
#include <sfx/mesh/mesh_io.hpp>
#include <sfx/preprocess/preprocess.hpp>

#include "commands.hpp"

namespace po = boost::program_options;

namespace sfx::cli {

std::vector<PreprocessStep> preprocess_steps_from(const std::vector<std::string>& texts, const std::string& option) {
  std::vector<PreprocessStep> steps;
  for (const auto& t : texts) {
    StepConfig s = parse_preprocess_option(t, option);
    steps.push_back({s.name, s.params});
  }
  return steps;
}

void print_preprocess_report(const std::string& source, const PreprocessReport& report) {
  for (const auto& st : report.steps) {
    std::cout << source << ": " << st.step << ":";
    for (const auto& [k, v] : st.changes) std::cout << " " << k << "=" << v;
    std::cout << "\n";
    for (const auto& note : st.notes) std::cout << "  " << note << "\n";
  }
}

namespace {

po::options_description preprocess_options() {
  po::options_description d;
  d.add_options()("step", po::value<std::vector<std::string>>()->value_name("NAME[:name=value,...]")->composing(),
                  "a repair step, applied in the order given (`sfx help preprocess-steps`)")(
      "out", po::value<std::string>()->value_name("FILE")->required(), "the repaired mesh (.off or .ply)")(
      "keep-scale", po::bool_switch(), "keep the coordinates (default: normalized into the unit sphere)");
  return d;
}

int run(const po::variables_map& vm) {
  const std::string mesh_path = option_value<std::string>(vm, "mesh");
  const std::string out = option_value<std::string>(vm, "out");
  const auto steps_text = option_value<std::vector<std::string>>(vm, "step");
  const bool keep_scale = option_value<bool>(vm, "keep-scale");
  if (mesh_path.empty() || out.empty()) {
    std::cerr << "sfx preprocess: needs MESH and --out FILE (try `sfx help preprocess`)\n";
    return 2;
  }
  const auto steps = preprocess_steps_from(steps_text, "--step");
  MeshLoadOptions lo;
  lo.normalize = !keep_scale;
  PreprocessReport report;
  const TriangleMesh mesh = load_preprocessed(mesh_path, steps, lo, &report);
  write_mesh(mesh, out);
  print_preprocess_report(mesh_path, report);
  std::cout << mesh_path << ": valid closed 2-manifold, " << mesh.vertex_count() << " vertices, " << mesh.face_count()
            << " faces; wrote " << out << "\n";
  return 0;
}

}  // namespace

Command preprocess_command() {
  return {"preprocess",
          "repair a mesh, polygon soup or point cloud into a closed 2-manifold",
          "  Applies the steps in order (as a `preprocess:` block of an experiment would), validates the result\n"
          "  as a closed 2-manifold, writes it (.off or .ply; normalized into the unit sphere unless\n"
          "  --keep-scale) and prints what every step changed. MESH may be a point cloud (.xyz/.pwn, PLY with\n"
          "  normals) when the first step is from-points. Steps: from-points, orient (alias from-soup), stitch,\n"
          "  fill-holes, components, remesh, simplify; `sfx help preprocess-steps` lists their parameters.\n",
          {{"mesh", "MESH", "the mesh, polygon soup or point cloud to repair"}},
          preprocess_options,
          run};
}

}  // namespace sfx::cli
