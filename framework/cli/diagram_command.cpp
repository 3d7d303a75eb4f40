// `sfx diagram FILE [--to FORM] [--out FILE] [--info]`: read a size function (text or .sfxd),
// show it, or convert it between the text form and the binary forms.
#include <iostream>
#include <optional>
#include <sstream>

#include <boost/program_options.hpp>

#include <sfx/persistence/diagram_io.hpp>
#include <sfx/persistence/persistence.hpp>

#include "commands.hpp"

namespace po = boost::program_options;

namespace sfx::cli {

namespace {

std::string describe(const std::optional<DescriptorEncoding>& e) {
  if (!e) return "diagram text";
  switch (*e) {
    case DescriptorEncoding::exact:
      return "binary, version 1 (exact, binary64)";
    case DescriptorEncoding::compact_exact:
      return "binary, version 2 (compact, binary64)";
    case DescriptorEncoding::compact_single:
      return "binary, version 2 (compact, binary32)";
  }
  return "?";
}

po::options_description diagram_options() {
  po::options_description d;
  d.add_options()("to", po::value<std::string>()->value_name("text|exact|compact|compact-exact")->default_value("text"),
                  "the form to print or write (see above)")("out", po::value<std::string>()->value_name("FILE"),
                                                            "write to FILE instead of printing (binary forms need it)")(
      "info", "print the form found, the counts, the sizes of both binary forms and the compact bound");
  return d;
}

int run(const po::variables_map& vm) {
  const std::string file = option_value<std::string>(vm, "file");
  const std::string to = option_value<std::string>(vm, "to");
  const std::string out = option_value<std::string>(vm, "out");
  if (file.empty()) {
    std::cerr << "sfx diagram: needs a FILE (try `sfx help diagram`)\n";
    return 2;
  }
  if (to != "text" && to != "exact" && to != "compact" && to != "compact-exact") {
    std::cerr << "sfx diagram: --to must be text, exact, compact or compact-exact, found '" << to << "'\n";
    return 2;
  }
  if (vm.count("info") && (!vm["to"].defaulted() || vm.count("out"))) {
    std::cerr << "sfx diagram: --info only describes FILE; run it without --to and --out\n";
    return 2;
  }
  if (to != "text" && out.empty() && !vm.count("info")) {
    std::cerr << "sfx diagram: --to " << to << " is a binary form: give --out FILE\n";
    return 2;
  }

  std::optional<DescriptorEncoding> found;
  const SizeFunction sf = read_size_function_file(file, &found);
  if (vm.count("info")) {
    // Composed first: an error on the way (e.g. a re-encoding refused) must not leave half a line.
    std::ostringstream line;
    line << file << ": " << describe(found) << ", " << cornerpoint_count(sf) << " cornerpoints ("
         << sf.cornerpoints.size() << " distinct), " << cornerline_count(sf) << " cornerlines; "
         << encode_size_function(sf).size() << " bytes exact, "
         << encode_size_function(sf, DescriptorEncoding::compact_single).size()
         << " bytes compact (binary32, moves no point more than " << compact_single_error_bound(sf) << ")\n";
    std::cout << line.str();
    return 0;
  }
  if (to == "text") {
    if (out.empty())
      std::cout << to_diagram_text(sf);
    else
      write_size_function_text_file(out, sf);
    return 0;
  }
  const DescriptorEncoding target = to == "compact"         ? DescriptorEncoding::compact_single
                                    : to == "compact-exact" ? DescriptorEncoding::compact_exact
                                                            : DescriptorEncoding::exact;
  write_size_function_file(out, sf, target);
  return 0;
}

}  // namespace

Command diagram_command() {
  return {"diagram",
          "show a size function (text or .sfxd) or convert it between forms",
          "  Reads a size function, as diagram text (`birth death` per line, `inf` for cornerlines; what\n"
          "  output.diagrams writes, GUDHI and Hera read) or as an .sfxd binary descriptor (output.binary_diagrams),\n"
          "  and prints it as text, or writes it to --out in the form --to names:\n"
          "    exact          binary version 1, binary64, lossless (20 bytes per cornerpoint)\n"
          "    compact-exact  binary version 2, binary64, lossless (17 bytes per cornerpoint)\n"
          "    compact        binary version 2, binary32 (9 bytes per cornerpoint); every value rounded to the\n"
          "                   nearest float, so no point moves more than 2^-24 of the largest value\n",
          {{"file", "FILE", "a size function: diagram text or an .sfxd descriptor"}},
          diagram_options,
          run};
}

}  // namespace sfx::cli
