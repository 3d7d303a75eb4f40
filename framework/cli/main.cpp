// The `sfx` command line. Exit status: 0 success, 1 run failure, 2 usage or configuration
// error, 3 run completed but some models failed (listed on stderr and in results.json).
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <boost/system/system_error.hpp>
#include <boost/program_options.hpp>

#include <sfx/error.hpp>
#include <sfx/version.hpp>

#include "commands.hpp"

namespace po = boost::program_options;

namespace {

const char* const kUsage =
    "usage: sfx <command> [options]\n"
    "\n"
    "commands:\n"
    "  run EXPERIMENT.yaml [-j N] [--out DIR] [--quiet] [--strict] [--no-cache]\n"
    "                           run an experiment: descriptors, distances, evaluation, sweep, report\n"
    "  plugins [--kind K] [--json] [--doc] [--plugin-path DIR]... [--experiment FILE]\n"
    "                           list the loaded plugins with their parameters\n"
    "  skeleton MESH --mapping NAME [--levels N] [--param k=v]... --out PREFIX\n"
    "                           write a mesh's skeletal graph (OBJ) and its regions (PLY)\n"
    "  preprocess MESH --step NAME[:k=v,...]... --out FILE\n"
    "                           repair a mesh, polygon soup or point cloud into a closed 2-manifold\n"
    "  synth --out DIR [--per-class N] [--seed S] [--faces F]\n"
    "                           generate the project's own classed shapes (closed manifolds)\n"
    "  diagram FILE [--to text|exact|compact|compact-exact] [--out FILE] [--info]\n"
    "                           show a size function (text or .sfxd) or convert it between forms\n"
    "  help [COMMAND]           show help for a command\n"
    "\n"
    "options:\n"
    "  --version                print the version and the plugin API/ABI it was built for\n"
    "\n"
    "exit status: 0 success, 1 run failure, 2 usage or configuration error,\n"
    "             3 finished but some models (or descriptors) failed (see stderr / results.json)\n";

int help(const std::vector<std::string>& args) {
  if (args.empty()) {
    std::cout << kUsage;
    return 0;
  }
  if (args.size() > 1) {
    std::cerr << "sfx help: takes one topic, found " << args.size() << " ('" << args[1] << "' is extra)\n";
    return 2;
  }
  const auto text = sfx::cli::command_help(args[0]);
  if (text.empty()) {
    std::cerr << "sfx: unknown command '" << args[0] << "'\n" << kUsage;
    return 2;
  }
  std::cout << text;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string command = args[0];
  std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (command == "--version" || command == "version") {
      std::cout << "sfx " << SFX_VERSION_STRING << " (plugin API " << SFX_PLUGIN_API_VERSION << ", ABI "
                << SFX_ABI_TAG << ")\n";
      return 0;
    }
    if (command == "help" || command == "--help" || command == "-h") return help(rest);
    if (std::find_if(rest.begin(), rest.end(), [](const std::string& a) { return a == "--help" || a == "-h"; }) !=
            rest.end() &&
        !sfx::cli::command_help(command).empty())
      return help({command});
    if (command == "run") return sfx::cli::run_command(rest);
    if (command == "plugins") return sfx::cli::plugins_command(rest);
    if (command == "skeleton") return sfx::cli::skeleton_command(rest);
    if (command == "synth") return sfx::cli::synth_command(rest);
    if (command == "preprocess") return sfx::cli::preprocess_command(rest);
    if (command == "diagram") return sfx::cli::diagram_command(rest);
    std::cerr << "sfx: unknown command '" << command << "' (try `sfx help`)\n";
    return 2;
  } catch (const po::error& e) {
    std::cerr << "sfx " << command << ": " << e.what() << " (try `sfx help " << command << "`)\n";
    return 2;
  } catch (const sfx::ConfigError& e) {
    std::cerr << "sfx: error: " << e.what() << "\n";
    return 2;
  } catch (const sfx::Error& e) {
    std::cerr << "sfx: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "sfx: error: out of memory; an input or a parameter asks for more than this machine has"
              << (command == "diagram" ? std::string(" (check the size function's multiplicities)")
                                       : std::string(" (check the mesh sizes, dataset.max_faces and the preprocess "
                                                     "steps' targets)"))
              << "\n";
    return 1;
  } catch (const boost::system::system_error& e) {  // filesystem errors: they name the path
    std::cerr << "sfx: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "sfx: internal error: " << e.what() << "\n";
    return 1;
  }
}
