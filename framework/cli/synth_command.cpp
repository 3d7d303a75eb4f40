// `sfx synth --out DIR`: the project's own classed shapes (no download needed).
#include <charconv>
#include <iostream>
#include <limits>

#include <boost/program_options.hpp>

#include <sfx/synth/synth.hpp>

#include "commands.hpp"

namespace po = boost::program_options;

namespace sfx::cli {

namespace {

po::options_description synth_options() {
  po::options_description d;
  // Signed, so that a negative count is refused instead of wrapping to 2^64 - 1; the seed is
  // parsed below, since program_options would wrap -1 to 2^64 - 1.
  d.add_options()("out", po::value<std::string>()->value_name("DIR")->required(), "the folder to write")(
      "per-class", po::value<long long>()->value_name("N")->default_value(6), "models per class, 1 to 1000")(
      "seed", po::value<std::string>()->value_name("S")->default_value("1"),
      "random seed, 0 to 2^64 - 1 (the same seed gives the same files)")(
      "faces", po::value<long long>()->value_name("F")->default_value(4000), "faces per model, 1000 to 1000000");
  return d;
}

int run(const po::variables_map& vm) {
  const std::string out = option_value<std::string>(vm, "out");
  const long long per_class = option_value<long long>(vm, "per-class");
  const long long faces = option_value<long long>(vm, "faces");
  const std::string seed_text = option_value<std::string>(vm, "seed");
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
  std::cout << "wrote " << models.size() << " models in " << synth_classes().size() << " classes and " << out
            << "/classes.csv\n";
  return 0;
}

}  // namespace

Command synth_command() {
  return {"synth",
          "generate the project's own classed shapes (closed manifolds)",
          "  Generates closed 2-manifold meshes in classes (biped, fourleg, cup, glasses, teddy, part) with\n"
          "  intra-class variation and random similarity transforms, plus DIR/classes.csv. Deterministic for a seed.\n",
          {},
          synth_options,
          run};
}

}  // namespace sfx::cli
