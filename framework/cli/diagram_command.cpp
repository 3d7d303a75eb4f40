// `sfx diagram FILE [--to FORM] [--out FILE] [--info]`: read a size function (text or .sfxd),
// show it, or convert it between the text form and the binary forms.
#include <iostream>
#include <optional>
#include <sstream>

#include <boost/program_options.hpp>

#include <sfx/diagram_io.hpp>
#include <sfx/persistence.hpp>

#include "commands.hpp"

namespace po = boost::program_options;

namespace sfx::cli {

namespace {

std::string describe(const std::optional<DescriptorEncoding>& e) {
  if (!e) return "diagram text";
  switch (*e) {
    case DescriptorEncoding::exact: return "binary, version 1 (exact, binary64)";
    case DescriptorEncoding::compact_exact: return "binary, version 2 (compact, binary64)";
    case DescriptorEncoding::compact_single: return "binary, version 2 (compact, binary32)";
  }
  return "?";
}

}  // namespace

int diagram_command(const std::vector<std::string>& args) {
  po::options_description opts("sfx diagram options");
  std::string file, to = "text", out;
  opts.add_options()("file", po::value(&file), "size function file")("to", po::value(&to), "form")(
      "out", po::value(&out), "output file")("info", "summary only");
  po::positional_options_description pos;
  pos.add("file", 1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(opts).positional(pos).run(), vm);
  po::notify(vm);
  if (file.empty()) {
    std::cerr << "sfx diagram: needs a FILE (try `sfx help diagram`)\n";
    return 2;
  }
  if (to != "text" && to != "exact" && to != "compact" && to != "compact-exact") {
    std::cerr << "sfx diagram: --to must be text, exact, compact or compact-exact, found '" << to << "'\n";
    return 2;
  }
  if (vm.count("info") && (vm.count("to") || vm.count("out"))) {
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

}  // namespace sfx::cli
