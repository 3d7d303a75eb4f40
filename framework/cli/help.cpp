// The command table, and the help and command-line parsing generated from it.
#include <sstream>

#include <sfx/core/text.hpp>
#include <sfx/preprocess/degrade.hpp>
#include <sfx/preprocess/preprocess.hpp>

#include "commands.hpp"

namespace sfx::cli {

namespace {

constexpr std::size_t kWidth = 79;

// Listed by every command; main() answers it before the command parses anything.
po::options_description help_option() {
  po::options_description d;
  d.add_options()("help,h", "show this help");
  return d;
}

// The parsed form of an operand: a hidden option.
po::options_description operand_options(const Command& c) {
  po::options_description d;
  for (const auto& o : c.operands) d.add_options()(o.option.c_str(), po::value<std::string>(), o.doc.c_str());
  return d;
}

// "-j N", "--out DIR", "--quiet": how one option is written on a command line.
std::string spelled(const po::option_description& d) {
  const std::string short_name = d.canonical_display_name(po::command_line_style::allow_dash_for_short);
  std::string s = short_name.size() == 2 && short_name[0] == '-' ? short_name : "--" + d.long_name();
  if (d.semantic()->max_tokens() > 0) {
    const std::string value = d.format_parameter();  // "DIR" or "N (=15)"
    s += " " + value.substr(0, value.find(' '));
  }
  return s;
}

// The usage line's words: operands, then each option (bracketed unless required).
std::vector<std::string> usage_words(const Command& c) {
  std::vector<std::string> words{c.name};
  for (const auto& o : c.operands) words.push_back(o.metavar);
  const po::options_description named = c.options();  // kept: options() refers into it
  for (const auto& d : named.options()) {
    const bool required = d->semantic()->is_required();
    words.push_back((required ? "" : "[") + spelled(*d) + (required ? "" : "]") +
                    (d->semantic()->is_composing() ? "..." : ""));
  }
  return words;
}

std::string preprocess_steps_help() {
  // One parameter: name (type, default, range or choices)  doc
  auto describe = [](const ParamSpec& p) {
    std::string line =
        "      " + p.name + " (" + to_string(p.type) + ", default " + format_param_value(p.default_value);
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

}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {run_command(),        plugins_command(), skeleton_command(),
                                           preprocess_command(), synth_command(),   diagram_command()};
  return all;
}

const Command* find_command(const std::string& name) {
  for (const auto& c : commands())
    if (c.name == name) return &c;
  return nullptr;
}

std::string usage_line(const Command& command, std::size_t indent) {
  // The first word is the command's name; continuation lines start under its first operand.
  std::string out;
  std::size_t column = indent;
  const std::size_t hang = indent + command.name.size() + 1;
  for (const auto& w : usage_words(command)) {
    if (!out.empty() && column + 1 + w.size() > kWidth) {
      out += "\n" + std::string(hang, ' ');
      column = hang;
    } else if (!out.empty()) {
      out += ' ';
      ++column;
    }
    out += w;
    column += w.size();
  }
  return out;
}

std::string command_help(const Command& command) {
  std::ostringstream out;
  out << "usage: sfx " << usage_line(command, 11) << "\n" << command.description;
  if (!command.operands.empty()) {
    out << "\narguments:\n";
    for (const auto& o : command.operands) out << "  " << o.metavar << "  " << o.doc << "\n";
  }
  // Option by option: an added group would be printed after a blank line.
  po::options_description listed("options", static_cast<unsigned>(kWidth + 1));
  const po::options_description named = command.options(), help = help_option();
  for (const auto& d : named.options()) listed.add(d);
  for (const auto& d : help.options()) listed.add(d);
  out << "\n" << listed;
  return out.str();
}

std::string help_topic(const std::string& topic) {
  if (const Command* c = find_command(topic)) return command_help(*c);
  if (topic == "preprocess-steps") return preprocess_steps_help();
  if (topic == "help")
    return "usage: sfx help [COMMAND]\n  Shows the commands, or one command's options (also `sfx COMMAND --help`).\n";
  return "";
}

std::string overview() {
  std::string out = "usage: sfx <command> [options]\n\ncommands:\n";
  for (const auto& c : commands()) out += "  " + usage_line(c, 2) + "\n" + std::string(27, ' ') + c.summary + "\n";
  out +=
      "  help [COMMAND]           show help for a command (also `sfx COMMAND --help`)\n"
      "\n"
      "options:\n"
      "  --version                print the version and the plugin API/ABI it was built for\n"
      "\n"
      "exit status: 0 success, 1 run failure, 2 usage or configuration error,\n"
      "             3 finished but some models (or descriptors) failed (see stderr / results.json)\n";
  return out;
}

po::variables_map parse_command_line(const Command& command, const std::vector<std::string>& args) {
  po::options_description all;
  all.add(command.options()).add(operand_options(command)).add(help_option());
  // Each operand once; without operands a stray word is an error, not silently ignored.
  po::positional_options_description positional;
  for (const auto& o : command.operands) positional.add(o.option.c_str(), 1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(all).positional(positional).run(), vm);
  po::notify(vm);
  return vm;
}

}  // namespace sfx::cli
