// `sfx preprocess MESH --step NAME[:k=v,...]... --out FILE`: repair one mesh the way a
// `preprocess:` block would, write it, and say what every step changed.
#include <iostream>

#include <boost/program_options.hpp>

#include <sfx/experiment.hpp>
#include <sfx/mesh_io.hpp>
#include <sfx/preprocess.hpp>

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

int preprocess_command(const std::vector<std::string>& args) {
  po::options_description opts("sfx preprocess options");
  std::string mesh_path, out;
  std::vector<std::string> steps_text;
  bool keep_scale = false;
  opts.add_options()("mesh", po::value(&mesh_path), "mesh or point cloud")("step", po::value(&steps_text), "step")(
      "out", po::value(&out), "output mesh")("keep-scale", po::bool_switch(&keep_scale), "no normalization");
  po::positional_options_description pos;
  pos.add("mesh", 1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(opts).positional(pos).run(), vm);
  po::notify(vm);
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

}  // namespace sfx::cli
