// Experiment-file validation: every error names file:line:column and what was expected.
#include <catch2/catch.hpp>

#include <sfx/core/registry.hpp>
#include <sfx/core/text.hpp>
#include <sfx/experiment/dataset.hpp>
#include <sfx/experiment/experiment.hpp>

#include "support/temp_dir.hpp"

namespace {

class Echo final : public sfx::MappingFunction {
 public:
  explicit Echo(const sfx::Params&) {}
  sfx::ScalarField evaluate(const sfx::TriangleMesh& m) const override {
    return {std::vector<double>(m.vertex_count())};
  }
};
class Flat final : public sfx::MeasuringFunction {
 public:
  explicit Flat(const sfx::Params&) {}
  std::vector<double> evaluate(const sfx::SizeGraphInput& in) const override {
    return std::vector<double>(in.graph.node_count());
  }
};
class Nil final : public sfx::Distance {
 public:
  explicit Nil(const sfx::Params&) {}
  double evaluate(const sfx::SizeFunction&, const sfx::SizeFunction&) const override { return 0; }
};

void register_test_plugins(sfx::Registrar& r) {
  r.add(sfx::make_mapping_plugin<Echo>(
      {"geo-test",
       "1.0.0",
       "test mapping",
       "",
       {sfx::ParamSpec::integer("samples", 32, 1, 1000, "sample count"),
        sfx::ParamSpec::real("scale", 0.5, 0.0, 1.0, "scale"), sfx::ParamSpec::boolean("exact", false, "exactness"),
        sfx::ParamSpec::string("label", "x", "free text"),
        sfx::ParamSpec::choice("geodesic", "heat", {"heat", "exact", "dijkstra"}, "method")}}));
  r.add(sfx::make_measuring_plugin<Flat>({"area-test", "1.0.0", "test measuring", "", {}}));
  r.add(sfx::make_distance_plugin<Nil>({"match-test", "1.0.0", "test distance", "", {}}));
}

const char* const kGood = R"(sfx: 1
name: t
dataset:
  root: data
  classes: classes.csv
skeleton:
  levels: 15
mappings:
  f3: {plugin: geo-test, params: {samples: 64, scale: 0.25, exact: true, label: hi, geodesic: exact}}
  f1: geo-test
measurings:
  area: area-test
distances:
  match: match-test
descriptors:
  - {mapping: [f3, f1], measuring: all, distance: match}
)";

std::string error_of(const std::string& text, bool resolve = true) {
  try {
    auto ex = sfx::parse_experiment_text(text, "/tmp/exp.yaml");
    if (resolve) {
      sfx::PluginRegistry registry;
      registry.add_static(&register_test_plugins);
      sfx::resolve_experiment(ex, registry);
    }
  } catch (const sfx::ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  auto pos = s.find(from);
  REQUIRE(pos != std::string::npos);
  return s.replace(pos, from.size(), to);
}

}  // namespace

using Catch::Matchers::Contains;

TEST_CASE("a valid experiment parses, expands products and resolves typed parameters", "[config]") {
  auto ex = sfx::parse_experiment_text(kGood, "/tmp/exp.yaml");
  sfx::PluginRegistry registry;
  registry.add_static(&register_test_plugins);
  sfx::resolve_experiment(ex, registry);
  CHECK(ex.name == "t");
  CHECK(ex.dataset.root == "/tmp/data");
  CHECK(ex.dataset.classes == "/tmp/data/classes.csv");
  REQUIRE(ex.descriptors.size() == 2);
  CHECK(ex.descriptors[0].id() == "f3/area/match");
  CHECK(ex.descriptors[1].id() == "f1/area/match");
  const auto* f3 = ex.mapping("f3");
  REQUIRE(f3);
  CHECK(f3->params.get_int("samples") == 64);
  CHECK(f3->params.get_real("scale") == 0.25);
  CHECK(f3->params.get_bool("exact"));
  CHECK(f3->params.get_string("label") == "hi");
  CHECK(f3->params.get_string("geodesic") == "exact");
  CHECK(ex.mapping("f1")->params.get_int("samples") == 32);  // default
  CHECK(ex.mapping("f1")->params.canonical() == "exact=false;geodesic=heat;label=x;samples=32;scale=0.5");
}

TEST_CASE("a misspelt key is reported at its line and column with the closest key", "[config]") {
  const auto msg = error_of(replace(kGood, "  levels: 15", "  levles: 15"), false);
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:7:3: unknown key 'levles' in skeleton"));
  CHECK_THAT(msg, Contains("did you mean 'levels'?"));
}

TEST_CASE("output.binary_diagrams takes exact, compact or none; a typo is located and corrected", "[config]") {
  CHECK(sfx::parse_experiment_text(kGood, "/tmp/exp.yaml").output.binary_diagrams.empty());
  CHECK(sfx::parse_experiment_text(std::string(kGood) + "output: {binary_diagrams: compact}\n", "/tmp/exp.yaml")
            .output.binary_diagrams == "compact");
  CHECK(sfx::parse_experiment_text(std::string(kGood) + "output: {binary_diagrams: exact}\n", "/tmp/exp.yaml")
            .output.binary_diagrams == "exact");
  CHECK(sfx::parse_experiment_text(std::string(kGood) + "output: {binary_diagrams: none}\n", "/tmp/exp.yaml")
            .output.binary_diagrams.empty());
  const auto msg = error_of(std::string(kGood) + "output:\n  binary_diagrams: compakt\n", false);
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:18:20: unknown output.binary_diagrams 'compakt'"));
  CHECK_THAT(msg, Contains("did you mean 'compact'?"));
}

TEST_CASE("an unknown top-level section is refused", "[config]") {
  const auto msg = error_of(std::string(kGood) + "evaluaton: {}\n", false);
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:17:1: unknown key 'evaluaton'"));
  CHECK_THAT(msg, Contains("did you mean 'evaluation'?"));
}

TEST_CASE("a quote that is never closed is a syntax error at the quote", "[config]") {
  // yaml-cpp itself runs such a scalar to the end of the file.
  CHECK_THAT(error_of(std::string(kGood) + "output:\n  dir: \"out/q\n", false),
             Contains("exp.yaml:18:8: YAML syntax error: the double quote opened here is never closed"));
  CHECK_THAT(error_of(replace(kGood, "name: t", "name: 'base"), false),
             Contains("exp.yaml:2:7: YAML syntax error: the single quote opened here is never closed"));
  // Escapes and doubled quotes inside closed scalars are fine.
  CHECK(error_of(replace(kGood, "name: t", "name: \"a\\\"b\""), false).find("never closed") == std::string::npos);
  CHECK(error_of(replace(kGood, "name: t", "name: 'it''s'"), false).find("never closed") == std::string::npos);
}

TEST_CASE("YAML syntax errors give line and column", "[config]") {
  const auto msg = error_of("sfx: 1\ndataset: {root: [a, b\n", false);
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:"));
  CHECK_THAT(msg, Contains("YAML syntax error"));
}

TEST_CASE("unknown plugin names point at the plugin and suggest", "[config]") {
  const auto msg = error_of(replace(kGood, "f1: geo-test", "f1: geo-tset"));
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:10:7: unknown mapping plugin 'geo-tset'"));
  CHECK_THAT(msg, Contains("did you mean geo-test?"));
}

TEST_CASE("unknown parameter: plugin, parameter, closest and line:column", "[config]") {
  const auto msg = error_of(replace(kGood, "samples: 64", "sample: 64"));
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:9:35: plugin 'geo-test' has no parameter 'sample'"));
  CHECK_THAT(msg, Contains("did you mean 'samples'?"));
}

TEST_CASE("wrong parameter types are reported with expected and found", "[config]") {
  CHECK_THAT(error_of(replace(kGood, "samples: 64", "samples: 6.4")),
             Contains("parameter 'samples': expected integer, found '6.4'"));
  CHECK_THAT(error_of(replace(kGood, "samples: 64", "samples: \"64\"")),
             Contains("parameter 'samples': expected integer, found '64'"));
  CHECK_THAT(error_of(replace(kGood, "exact: true", "exact: maybe")),
             Contains("parameter 'exact': expected boolean (true or false), found 'maybe'"));
  CHECK_THAT(error_of(replace(kGood, "scale: 0.25", "scale: [1]")),
             Contains("parameter 'scale': expected real, found a list or mapping"));
  CHECK_THAT(error_of(replace(kGood, "scale: 0.25", "scale: .nan")), Contains("expected real (a finite number)"));
}

TEST_CASE("booleans take YAML's spellings in any case; a parameter without a value is named as such", "[config]") {
  for (const char* yes : {"true", "True", "TRUE", "yes", "On"}) {
    INFO(yes);
    CHECK(error_of(replace(kGood, "exact: true", std::string("exact: ") + yes)).empty());
  }
  CHECK_THAT(error_of(replace(kGood, "exact: true", "exact: tru")),
             Contains("expected boolean (true or false), found 'tru'"));
  CHECK_THAT(error_of(replace(kGood, "scale: 0.25", "scale: ~")),
             Contains("parameter 'scale': expected real") && Contains("found nothing (null)"));
  CHECK_THAT(error_of(replace(kGood, "skeleton:\n  levels: 15", "skeleton:\n  levels: 15\n  refine: FALSE"), false),
             !Contains("must be true or false"));
}

TEST_CASE("out-of-range parameters name the range", "[config]") {
  const auto msg = error_of(replace(kGood, "samples: 64", "samples: 5000"));
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:9:"));
  CHECK_THAT(msg, Contains("parameter 'samples': expected a value in [1, 1000], found 5000"));
}

TEST_CASE("enum parameters list their choices and suggest", "[config]") {
  const auto msg = error_of(replace(kGood, "geodesic: exact", "geodesic: dijkstr"));
  CHECK_THAT(msg, Contains("expected one of heat, exact or dijkstra, found 'dijkstr'"));
  CHECK_THAT(msg, Contains("did you mean 'dijkstra'?"));
}

TEST_CASE("descriptors must reference defined instances", "[config]") {
  const auto msg = error_of(replace(kGood, "measuring: all", "measuring: aera"), false);
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:16:"));
  CHECK_THAT(msg, Contains("no instance named 'aera'; did you mean 'area'?"));
}

TEST_CASE("schema version, missing sections and empty files are clear errors", "[config]") {
  CHECK_THAT(error_of("", false), Contains("the experiment file is empty"));
  CHECK_THAT(error_of(replace(kGood, "sfx: 1", "sfx: 2"), false), Contains("must be in [1, 1]"));
  CHECK_THAT(error_of(replace(kGood, "sfx: 1\n", ""), false), Contains("missing 'sfx: 1'"));
  CHECK_THAT(error_of(replace(kGood, "  root: data\n", ""), false), Contains("dataset needs 'root: <folder>'"));
  CHECK_THAT(
      error_of(replace(kGood, "descriptors:\n  - {mapping: [f3, f1], measuring: all, distance: match}\n", ""), false),
      Contains("nothing to compute"));
}

TEST_CASE("a second document, a tab, a path as name, a 64-bit overflow: each gets its own message", "[config]") {
  CHECK_THAT(
      error_of(std::string(kGood) + "---\nsfx: 1\n", false),
      Contains("/tmp/exp.yaml:17:1: a second YAML document (after '---'); an experiment file holds exactly one"));
  CHECK(error_of(std::string(kGood) + "---\n", false).empty());  // a bare separator at the end holds nothing
  CHECK(error_of("---\n" + std::string(kGood) + "...\n# done\n", false).empty());  // markers around one document
  CHECK_THAT(error_of(std::string(kGood) + "...\n--- {sfx: 1}\n", false),
             Contains("/tmp/exp.yaml:17:1: a second YAML document"));
  const std::string tab = error_of(replace(kGood, "  levels: 15", "\tlevels: 15"), false);
  CHECK_THAT(tab, Contains("YAML syntax error"));
  CHECK_THAT(tab, Contains("(the line holds a tab: YAML indents with spaces only)"));
  CHECK_THAT(error_of(replace(kGood, "name: t", "name: ../../evil"), false),
             Contains("/tmp/exp.yaml:2:7: name '../../evil' must be a plain name"));
  CHECK_THAT(error_of(replace(kGood, "name: t", "name: .."), false), Contains("must be a plain name"));
  CHECK_THAT(error_of(replace(kGood, "samples: 64", "samples: 99999999999999999999")),
             Contains("parameter 'samples': expected a value in [1, 1000], found 99999999999999999999"));
  CHECK_THAT(error_of(replace(kGood, "levels: 15", "levels: 99999999999999999999"), false),
             Contains("found 99999999999999999999"));
  CHECK_THROWS_WITH(sfx::parse_experiment("/tmp"), Contains("/tmp: is a folder; give the experiment's YAML file"));
}

TEST_CASE("duplicate keys are refused", "[config]") {
  CHECK_THAT(error_of(replace(kGood, "  levels: 15", "  levels: 15\n  levels: 16"), false),
             Contains("duplicate key 'levels' in skeleton"));
}

TEST_CASE("explicit levels must increase, an absurd sweep is refused before any work", "[config]") {
  CHECK_THAT(error_of(replace(kGood, "levels: 15", "levels: [0.2, 0.1]"), false),
             Contains("skeleton.levels must be strictly increasing"));
  CHECK_THAT(error_of(std::string(kGood) + "limits: {max_descriptors: 1}\n", false),
             Contains("the experiment builds 2 descriptors, more than limits.max_descriptors = 1"));
}

TEST_CASE("a sweep expands every mapping x measuring pair", "[config]") {
  auto text = std::string(kGood) +
              "sweep: {mappings: all, measurings: [area], distance: match, training: {per_class: 2, seed: 7}}\n";
  auto ex = sfx::parse_experiment_text(text, "/tmp/exp.yaml");
  CHECK(ex.sweep.enabled);
  CHECK(ex.sweep.mappings == std::vector<std::string>{"f3", "f1"});
  CHECK(ex.sweep.training.mode == sfx::TrainingConfig::Mode::per_class);
  CHECK(ex.sweep.training.per_class == 2);
  CHECK(ex.sweep.training.seed == 7);
  CHECK(ex.descriptors.size() == 2);  // same pairs as the explicit list: not duplicated
}

TEST_CASE("preprocess steps parse in order with typed parameters and enter cache keys", "[config][preprocess]") {
  auto ex = sfx::parse_experiment_text(std::string(kGood) +
                                           "preprocess:\n"
                                           "  - orient\n"
                                           "  - fill-holes: {max_hole_edges: 200, fair: false}\n"
                                           "  - components: {policy: largest}\n",
                                       "/tmp/exp.yaml");
  sfx::PluginRegistry registry;
  registry.add_static(&register_test_plugins);
  sfx::resolve_experiment(ex, registry);
  REQUIRE(ex.preprocess.size() == 3);
  CHECK(ex.preprocess[0].name == "orient");
  CHECK(ex.preprocess[1].params.get_int("max_hole_edges") == 200);
  CHECK_FALSE(ex.preprocess[1].params.get_bool("fair"));
  CHECK(ex.preprocess[1].params.get_real("max_hole_diameter") == 0.25);  // default filled in
  CHECK(ex.preprocess[2].params.get_string("policy") == "largest");
  const std::string key = sfx::canonical_steps(ex.preprocess);
  CHECK_THAT(key, Contains("orient{"));
  CHECK_THAT(key, Contains("max_hole_edges=200"));
  CHECK(key.find("orient") < key.find("fill-holes"));

  // merge-by-hull's parameters are typed and keyed like the others.
  auto merge = sfx::parse_experiment_text(
      std::string(kGood) + "preprocess:\n  - components: {policy: merge-by-hull, max_gap: 0.2, bridge: tube}\n",
      "/tmp/exp.yaml");
  sfx::resolve_experiment(merge, registry);
  REQUIRE(merge.preprocess.size() == 1);
  CHECK(merge.preprocess[0].params.get_string("policy") == "merge-by-hull");
  CHECK(merge.preprocess[0].params.get_real("max_gap") == 0.2);
  CHECK(merge.preprocess[0].params.get_real("bridge_radius") == 0.02);  // default filled in
  CHECK_THAT(sfx::canonical_steps(merge.preprocess), Contains("bridge=tube"));
}

TEST_CASE("preprocess errors: unknown step, unknown parameter, bad value, bad shape", "[config][preprocess]") {
  // from-points anywhere but first failed only per model, at run time.
  CHECK_THAT(error_of(std::string(kGood) + "preprocess:\n  - orient\n  - from-points\n"),
             Contains("/tmp/exp.yaml:19:5: preprocess step 'from-points' must come first"));
  CHECK(error_of(std::string(kGood) + "preprocess:\n  - from-points\n  - orient\n").empty());
  auto msg = error_of(std::string(kGood) + "preprocess:\n  - fill-hole\n");
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:18:5: unknown preprocess step 'fill-hole'"));
  CHECK_THAT(msg, Contains("did you mean 'fill-holes'?"));
  msg = error_of(std::string(kGood) + "preprocess:\n  - fill-holes: {max_hole_edge: 3}\n");
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:18:18: preprocess step 'fill-holes' has no parameter 'max_hole_edge'"));
  CHECK_THAT(msg, Contains("did you mean 'max_hole_edges'?"));
  msg = error_of(std::string(kGood) + "preprocess:\n  - components: {policy: biggest}\n");
  CHECK_THAT(msg, Contains("preprocess step 'components', parameter 'policy': expected one of"));
  msg = error_of(std::string(kGood) + "preprocess:\n  - components: {policy: merge-by-hull, max_gap: 20}\n");
  CHECK_THAT(
      msg,
      Contains("/tmp/exp.yaml:18:50: preprocess step 'components', parameter 'max_gap': expected a value in [0, 10]"));
  msg = error_of(std::string(kGood) + "preprocess:\n  - fill-holes: 3\n", false);
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:18:17: preprocess step 'fill-holes' takes a mapping"));
  msg = error_of(std::string(kGood) + "preprocess: orient\n", false);
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:17:13: preprocess must be a list of steps"));
  msg = error_of(std::string(kGood) + "preprocess:\n  - {orient: {}, stitch: {}}\n", false);
  CHECK_THAT(msg, Contains("one step per list entry"));
}

TEST_CASE("robustness variants parse, resolve their degrade and repair steps, and check descriptors",
          "[config][robustness]") {
  const std::string rob =
      "robustness:\n"
      "  per_class: 2\n"
      "  seed: 7\n"
      "  descriptors: [f3/area/match]\n"
      "  variants:\n"
      "    simplified: {degrade: [{simplify: {vertex_fraction: 0.1}}]}\n"
      "    holes:\n"
      "      degrade: [{punch-holes: {count: 2}}]\n"
      "      preprocess: [fill-holes]\n";
  auto ex = sfx::parse_experiment_text(std::string(kGood) + rob, "/tmp/exp.yaml");
  sfx::PluginRegistry registry;
  registry.add_static(&register_test_plugins);
  sfx::resolve_experiment(ex, registry);
  REQUIRE(ex.robustness.variants.size() == 2);
  CHECK(ex.robustness.per_class == 2);
  CHECK(ex.robustness.seed == 7);
  CHECK(ex.robustness.descriptors == std::vector<std::string>{"f3/area/match"});
  CHECK(ex.robustness.variants[0].name == "simplified");
  CHECK(ex.robustness.variants[0].degrade.at(0).params.get_real("vertex_fraction") == 0.1);
  CHECK(ex.robustness.variants[1].degrade.at(0).params.get_int("count") == 2);
  CHECK(ex.robustness.variants[1].preprocess.at(0).name == "fill-holes");

  auto msg = error_of(std::string(kGood) + replace(rob, "punch-holes", "punch-hole"));
  CHECK_THAT(msg, Contains("unknown degrade step 'punch-hole'; did you mean 'punch-holes'?"));
  msg = error_of(std::string(kGood) + replace(rob, "f3/area/match", "f3/areas/match"), false);
  CHECK_THAT(msg, Contains("robustness.descriptors: no descriptor 'f3/areas/match'"));
  CHECK_THAT(msg, Contains("did you mean 'f3/area/match'?"));
  msg = error_of(std::string(kGood) + replace(rob, "    simplified: {degrade:", "    simplified: {degrad:"), false);
  CHECK_THAT(msg, Contains("unknown key 'degrad' in robustness.variants.simplified; did you mean 'degrade'?"));
  // Constraints between parameters and on the order of steps, at the step's line, not per model.
  msg = error_of(std::string(kGood) +
                 replace(rob, "{punch-holes: {count: 2}}", "{punch-holes: {min_radius: 0.5, max_radius: 0.1}}"));
  CHECK_THAT(msg, Contains("exp.yaml:24:") && Contains("min_radius 0.5 is above max_radius 0.1"));
  msg =
      error_of(std::string(kGood) + replace(rob, "[{punch-holes: {count: 2}}]", "[{sample-points: {}}, {noise: {}}]"));
  CHECK_THAT(msg, Contains("exp.yaml:24:") && Contains("'sample-points' must be the last"));
}

TEST_CASE("command-line preprocess options parse name:param=value lists against the catalogue",
          "[config][preprocess]") {
  const auto step = sfx::parse_preprocess_option("fill-holes:max_hole_edges=50,fair=false");
  CHECK(step.name == "fill-holes");
  CHECK(step.params.get_int("max_hole_edges") == 50);
  CHECK_FALSE(step.params.get_bool("fair"));
  CHECK(sfx::parse_preprocess_option("orient").params.get_real("merge_tolerance") == 1e-6);
  CHECK_THROWS_WITH(sfx::parse_preprocess_option("orient:tolerance"),
                    Contains("expected param=value, found 'tolerance'"));
  CHECK_THROWS_WITH(sfx::parse_preprocess_option("orien"), Contains("did you mean 'orient'?"));
}

TEST_CASE("the cache section takes booleans and refuses unknown keys", "[config]") {
  auto ex = sfx::parse_experiment_text(std::string(kGood) + "cache: {skeletal_graphs: false}\n", "/tmp/exp.yaml");
  CHECK_FALSE(ex.cache.skeletal_graphs);
  CHECK(ex.cache.fields);
  const auto msg = error_of(std::string(kGood) + "cache: {graphs: false}\n", false);
  CHECK_THAT(msg, Contains("/tmp/exp.yaml:17:9: unknown key 'graphs' in cache"));
}

TEST_CASE("sweep.distance names one distance or a list of them (an empty list was found while fuzzing the loader)",
          "[config]") {
  // An empty list used to escape as std::out_of_range from vector::at, with no file or line.
  const std::string sweep = "sweep: {mappings: all, measurings: all, distance: []}\n";
  CHECK_THAT(error_of(std::string(kGood) + sweep, false),
             Contains("/tmp/exp.yaml:") && Contains("sweep.distance selects no distance instance"));
  CHECK_THAT(
      error_of(std::string(kGood) + "sweep: {mappings: all, measurings: all, distance: [match, match]}\n", false),
      Contains("sweep.distance lists 'match' twice"));
  const std::string two = replace(kGood, "  match: match-test\n", "  match: match-test\n  other: match-test\n");
  const auto ex = sfx::parse_experiment_text(
      two + "sweep: {mappings: [f1], measurings: all, distance: [match, other]}\n", "/tmp/exp.yaml");
  CHECK(ex.sweep.distances == std::vector<std::string>{"match", "other"});
  int f1_descriptors = 0;
  for (const auto& d : ex.descriptors) f1_descriptors += d.mapping == "f1";
  CHECK(f1_descriptors == 2);  // f1/area/match and f1/area/other
}

TEST_CASE("fusion: every mistake is refused where it is written", "[config][fusion]") {
  const std::string sweep = "sweep: {mappings: all, measurings: all, distance: match, training: {per_class: 2}}\n";
  CHECK_THAT(
      error_of(std::string(kGood) + sweep + "fusion: {f: {normalize: ranks}}\n", false),
      Contains("exp.yaml:18:") && Contains("fusion.f.normalize must be rank") && Contains("did you mean 'rank'"));
  CHECK_THAT(error_of(std::string(kGood) + sweep + "fusion: {f: {weights: learnt}}\n", false),
             Contains("fusion.f.weights must be equal or learned") && Contains("did you mean 'learned'"));
  CHECK_THAT(error_of(std::string(kGood) + "fusion: {f: {weights: learned}}\n", false),
             Contains("learned needs the sweep's training set"));
  CHECK_THAT(error_of(std::string(kGood) + "fusion: {f: {members: {top: 3}}}\n", false),
             Contains("needs a 'sweep:' section"));
  CHECK_THAT(error_of(std::string(kGood) + "fusion: {f: {members: [f9/*]}}\n", false),
             Contains("fusion.f.members: no descriptor matches 'f9/*'"));
  CHECK_THAT(error_of(std::string(kGood) + "fusion: {f: {members: all, mix: 2}}\n", false),
             Contains("unknown key 'mix' in fusion.f"));
  CHECK_THAT(error_of(std::string(kGood) + "fusion: {a/b: {}}\n", false), Contains("must be a plain name"));
  // sweep.combine is gone: the message says what replaces it.
  CHECK_THAT(error_of(std::string(kGood) + "sweep: {mappings: all, distance: match, combine: {top_k: 3}}\n", false),
             Contains("sweep.combine was replaced by the 'fusion:' section") && Contains("members: {top: 3}"));
  const auto ex = sfx::parse_experiment_text(
      std::string(kGood) + sweep +
          "fusion:\n  a: {members: [\"f3/*\"], normalize: zscore}\n  b: {members: {top: 2}, weights: learned}\n  c:\n",
      "/tmp/exp.yaml");
  REQUIRE(ex.fusions.size() == 3);
  CHECK(ex.fusions[0].members == sfx::FusionConfig::Members::list);
  CHECK(ex.fusions[0].normalize == sfx::FusionConfig::Normalize::zscore);
  CHECK(ex.fusions[1].members == sfx::FusionConfig::Members::top);
  CHECK(ex.fusions[1].top == 2);
  CHECK(ex.fusions[1].weights == sfx::FusionConfig::Weights::learned);
  CHECK(ex.fusions[2].members == sfx::FusionConfig::Members::size_functions);  // the defaults
  CHECK(ex.fusions[2].normalize == sfx::FusionConfig::Normalize::rank);
}

TEST_CASE("a sweep over an empty list and a generated dataset of one model per class are refused where written",
          "[config]") {
  CHECK_THAT(error_of(std::string(kGood) + "sweep: {mappings: all, measurings: [], distance: match}\n", false),
             Contains("exp.yaml:17:") && Contains("sweep.measurings selects no measuring instance"));
  CHECK_THAT(error_of(std::string(kGood) + "sweep: {mappings: [], distance: match}\n", false),
             Contains("sweep.mappings selects no mapping instance"));
  CHECK_THAT(
      error_of(replace(kGood, "  classes: classes.csv", "  classes: classes.csv\n  generate: {per_class: 1}"), false),
      Contains("exp.yaml:6:") && Contains("dataset.generate.per_class"));
}

TEST_CASE("a missing class file is reported at the classes: line, a missing root at the root: line", "[config]") {
  const sfx::testing::TempDir dir("config-dataset-lines");
  auto ex = sfx::parse_experiment_text("sfx: 1\nname: t\ndataset:\n  root: " + dir.path() +
                                           "\n  classes: none.csv\nmappings: {f1: geo-test}\n"
                                           "measurings: {a: area-test}\ndistances: {m: match-test}\ndescriptors: "
                                           "[{mapping: f1, measuring: a, distance: m}]\n",
                                       "/tmp/exp.yaml");
  try {
    sfx::load_dataset(ex.dataset);
    FAIL("no error");
  } catch (const sfx::ConfigError& e) {
    CHECK_THAT(std::string(e.what()), Contains("class file not found (dataset.classes at /tmp/exp.yaml:5:"));
  }
  ex.dataset.root = dir.file("nowhere");
  try {
    sfx::load_dataset(ex.dataset);
    FAIL("no error");
  } catch (const sfx::ConfigError& e) {
    CHECK_THAT(std::string(e.what()), Contains("(dataset.root at /tmp/exp.yaml:4:"));
  }
}

TEST_CASE("a generated dataset's class file defaults to the classes.csv it writes", "[config]") {
  const auto ex = sfx::parse_experiment_text(replace(kGood, "  classes: classes.csv", "  generate: {per_class: 2}"),
                                             "/tmp/exp.yaml");
  CHECK(ex.dataset.classes == "/tmp/data/classes.csv");
  CHECK_THAT(error_of(replace(kGood, "  classes: classes.csv\n", ""), false),
             Contains("dataset needs 'classes: <file>'"));
}

TEST_CASE("glob_match: '*' stands for any run of characters, everything else for itself", "[config][fusion]") {
  CHECK(sfx::glob_match("f3/*/w1", "f3/radius-min/w1"));
  CHECK(sfx::glob_match("*", ""));
  CHECK(sfx::glob_match("*/*", "a/b/c"));
  CHECK(sfx::glob_match("f3/*", "f3/"));
  CHECK_FALSE(sfx::glob_match("f3/*/w1", "f3/radius-min/w2"));
  CHECK_FALSE(sfx::glob_match("f3", "f3/a"));
  CHECK_FALSE(sfx::glob_match("a*b*c", "aXbY"));
  CHECK(sfx::glob_match("a*b*c", "aXbYc"));
  CHECK(sfx::did_you_mean("aera", {"area", "rmin"}) == "; did you mean 'area'?");
  CHECK(sfx::did_you_mean("zzzz", {"area", "rmin"}).empty());
}
