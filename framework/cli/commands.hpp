#pragma once

#include <string>
#include <vector>

namespace sfx::cli {

std::string command_help(const std::string& command);  // empty if unknown
int run_command(const std::vector<std::string>& args);
int plugins_command(const std::vector<std::string>& args);
int skeleton_command(const std::vector<std::string>& args);
int synth_command(const std::vector<std::string>& args);

}  // namespace sfx::cli
