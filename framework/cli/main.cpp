// The `sfx` command line. Exit status: 0 success, 1 run failure, 2 usage or configuration
// error, 3 run completed but some models failed (listed on stderr and in results.json).
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <boost/program_options.hpp>
#include <boost/system/system_error.hpp>

#include <sfx/error.hpp>
#include <sfx/version.hpp>

#include "commands.hpp"

namespace po = boost::program_options;

namespace {

int help(const std::vector<std::string>& args) {
  if (args.empty()) {
    std::cout << sfx::cli::overview();
    return 0;
  }
  if (args.size() > 1) {
    std::cerr << "sfx help: takes one topic, found " << args.size() << " ('" << args[1] << "' is extra)\n";
    return 2;
  }
  const auto text = sfx::cli::help_topic(args[0]);
  if (text.empty()) {
    std::cerr << "sfx: unknown command '" << args[0] << "'\n" << sfx::cli::overview();
    return 2;
  }
  std::cout << text;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << sfx::cli::overview();
    return 2;
  }
  const std::string command = args[0];
  std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (command == "--version" || command == "version") {
      std::cout << "sfx " << SFX_VERSION_STRING << " (plugin API " << SFX_PLUGIN_API_VERSION << ", ABI " << SFX_ABI_TAG
                << ")\n";
      return 0;
    }
    if (command == "help" || command == "--help" || command == "-h") return help(rest);
    const sfx::cli::Command* known = sfx::cli::find_command(command);
    if (known && std::find_if(rest.begin(), rest.end(),
                              [](const std::string& a) { return a == "--help" || a == "-h"; }) != rest.end())
      return help({command});
    if (known) return known->run(sfx::cli::parse_command_line(*known, rest));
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
