// `sfx synth --out DIR`: the project's own classed shapes (no download needed).
#include <charconv>
#include <limits>
#include <iostream>

#include <boost/program_options.hpp>

#include <sfx/synth.hpp>

#include "commands.hpp"

namespace po = boost::program_options;

namespace sfx::cli {

int synth_command(const std::vector<std::string>& args) {
  po::options_description opts("sfx synth options");
  std::string out;
  // Signed, so that a negative count is refused instead of wrapping to 2^64 - 1.
  long long per_class = 6, faces = 4000;
  std::string seed_text = "1";  // parsed below: program_options would wrap -1 to 2^64 - 1
  opts.add_options()("out", po::value(&out), "folder")("per-class", po::value(&per_class), "models per class")(
      "seed", po::value(&seed_text), "seed")("faces", po::value(&faces), "target faces per model");
  po::variables_map vm;
  // No positional arguments: a stray word is an error, not silently ignored.
  po::store(po::command_line_parser(args).options(opts).positional({}).run(), vm);
  po::notify(vm);
  if (out.empty()) {
    std::cerr << "sfx synth: needs --out DIR (try `sfx help synth`)\n";
    return 2;
  }
  if (per_class < 1 || per_class > 1000) {
    std::cerr << "sfx synth: --per-class " << per_class << " is out of range; use 1 to 1000\n";
    return 2;
  }
  if (faces < 1) {
    std::cerr << "sfx synth: --faces " << faces << " is out of range; use 1000 to 1000000\n";
    return 2;
  }
  std::uint64_t seed = 0;
  {
    const char* begin = seed_text.data();
    const char* end = begin + seed_text.size();
    const auto parsed = std::from_chars(begin, end, seed);
    if (seed_text.empty() || parsed.ec != std::errc() || parsed.ptr != end) {
      std::cerr << "sfx synth: --seed '" << seed_text << "' is not a seed; use a whole number from 0 to "
                << std::numeric_limits<std::uint64_t>::max() << "\n";
      return 2;
    }
  }
  SynthOptions o;
  o.per_class = static_cast<std::size_t>(per_class);
  o.seed = seed;
  o.target_faces = static_cast<std::size_t>(faces);  // the range is checked by generate_dataset
  const auto models = generate_dataset(out, o, [](const SynthModel& m, std::size_t done, std::size_t total) {
    std::cerr << "\r" << done << "/" << total << " " << m.file << "        " << std::flush;
  });
  std::cerr << "\n";
  std::cout << "wrote " << models.size() << " models in " << synth_classes().size() << " classes and "
            << out << "/classes.csv\n";
  return 0;
}

}  // namespace sfx::cli
