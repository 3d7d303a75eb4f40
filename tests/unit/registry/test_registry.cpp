// The plugin loader against real plugin files built for the purpose (see CMakeLists.txt).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include <boost/filesystem.hpp>

#include <sfx/core/registry.hpp>
#include <sfx/plugin.hpp>

#include "support/builtin_plugins.hpp"

namespace {

std::string fixture(const std::string& name) { return std::string(SFX_FIXTURE_DIR) + "/" + name + "/" + name + ".so"; }

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

std::string load_error(sfx::PluginRegistry& registry, const std::string& path) {
  try {
    registry.load_library(path);
  } catch (const sfx::PluginError& e) {
    return e.what();
  }
  return "";
}

// A folder holding copies of the given fixtures.
std::string folder_with(const std::vector<std::string>& names, const std::string& tag) {
  namespace fs = boost::filesystem;
  fs::path dir = fs::temp_directory_path() / ("sfx-registry-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& n : names) fs::copy_file(fixture(n), dir / (n + ".so"));
  return dir.string();
}

// A plugin whose constructor reads a parameter its schema does not declare (a plugin bug).
class ReadsUndeclared final : public sfx::MeasuringFunction {
 public:
  explicit ReadsUndeclared(const sfx::Params& p) { (void)p.get_real("typo"); }
  std::vector<double> evaluate(const sfx::SizeGraphInput&) const override { return {}; }
};

void register_reads_undeclared(sfx::Registrar& registrar) {
  registrar.add(sfx::make_measuring_plugin<ReadsUndeclared>(
      {"reads-undeclared", "1.0.0", "test fixture", "reads a parameter it does not declare", {}}));
}

}  // namespace

TEST_CASE("a plugin that reads an undeclared parameter is named in the error", "[registry]") {
  sfx::PluginRegistry registry;
  registry.add_static(&register_reads_undeclared, "<test>");
  const auto* plugin = registry.find(sfx::PluginKind::measuring, "reads-undeclared");
  REQUIRE(plugin);
  try {
    (void)sfx::make_measuring(*plugin, sfx::Params{});
    FAIL("no error");
  } catch (const sfx::PluginError& e) {
    CHECK(contains(e.what(),
                   "measuring plugin 'reads-undeclared' (<test>) failed to initialise: plugin asked for "
                   "parameter 'typo', which its schema does not declare"));
  }
}

TEST_CASE("parameter types print as the SDK names them, and a wrong accessor says which type is declared",
          "[registry]") {
  CHECK(std::string(sfx::to_string(sfx::ParamType::integer)) == "integer");
  CHECK(std::string(sfx::to_string(sfx::ParamType::real)) == "real");
  CHECK(std::string(sfx::to_string(sfx::ParamType::boolean)) == "boolean");
  CHECK(std::string(sfx::to_string(sfx::ParamType::string)) == "string");
  CHECK(std::string(sfx::to_string(sfx::ParamType::choice)) == "choice");
  const sfx::Params p = sfx::default_params({sfx::ParamSpec::integer("levels", 15, 1, 100, "levels"),
                                             sfx::ParamSpec::boolean("exact", false, "exact"),
                                             sfx::ParamSpec::choice("method", "heat", {"heat", "exact"}, "m")});
  CHECK(p.get_real("levels") == 15.0);  // an integer widens to a real
  auto message = [](auto&& read) {
    try {
      read();
    } catch (const sfx::PluginError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message([&] { (void)p.get_int("exact"); }) ==
        "plugin read parameter 'exact' with get_int(), but its schema declares a boolean; use the accessor of the "
        "declared type");
  CHECK(contains(message([&] { (void)p.get_bool("levels"); }), "with get_bool(), but its schema declares an integer"));
  CHECK(contains(message([&] { (void)p.get_real("method"); }), "declares a string (string or choice)"));
  CHECK(contains(message([&] { (void)p.get_string("levels"); }),
                 "with get_string(), but its schema declares an integer"));
}

TEST_CASE("a good library registers all its plugins with their metadata", "[registry]") {
  sfx::PluginRegistry registry;
  registry.load_library(fixture("good"));
  const auto* m = registry.find(sfx::PluginKind::measuring, "fixture-constant");
  const auto* d = registry.find(sfx::PluginKind::distance, "fixture-zero");
  REQUIRE(m != nullptr);
  REQUIRE(d != nullptr);
  CHECK(m->library_path == fixture("good"));
  CHECK(m->library_name == "good");
  CHECK(m->library_version == "2.1.0");
  CHECK(m->descriptor.version == "1.0.0");
  REQUIRE(m->descriptor.params.size() == 1);
  CHECK(m->descriptor.params[0].name == "value");

  // The factory from the library builds a working object.
  sfx::Params p = sfx::default_params(m->descriptor.params);
  p.set("value", 4.0);
  auto fn = sfx::make_measuring(*m, p);
  sfx::TriangleMesh mesh;
  sfx::ScalarField f;
  sfx::SkeletalGraph g;
  g.nodes.resize(3);
  auto values = fn->evaluate({mesh, f, g});
  CHECK(values == std::vector<double>{4.0, 4.0, 4.0});
  // Kind mismatch is caught, not a crash.
  CHECK_THROWS_AS(sfx::make_mapping(*m, p), sfx::PluginError);
}

TEST_CASE("a library built for another plugin API version is refused, naming file and both versions", "[registry]") {
  sfx::PluginRegistry registry;
  const std::string msg = load_error(registry, fixture("wrong_api"));
  CHECK(contains(msg, fixture("wrong_api")));
  CHECK(contains(msg, "API version " + std::to_string(SFX_PLUGIN_API_VERSION + 41)));
  CHECK(contains(msg, "API version " + std::to_string(SFX_PLUGIN_API_VERSION)));
  CHECK(registry.plugins().empty());
}

TEST_CASE("a library built with another ABI is refused, naming both ABI tags", "[registry]") {
  sfx::PluginRegistry registry;
  const std::string msg = load_error(registry, fixture("wrong_abi"));
  CHECK(contains(msg, fixture("wrong_abi")));
  CHECK(contains(msg, "msvc-19;msvcprt;boost-1_60"));
  CHECK(contains(msg, SFX_ABI_TAG));
}

TEST_CASE("a duplicate plugin name is refused, naming both files", "[registry]") {
  sfx::PluginRegistry registry;
  registry.load_library(fixture("good"));
  const std::string msg = load_error(registry, fixture("duplicate"));
  CHECK(contains(msg, fixture("duplicate")));
  CHECK(contains(msg, fixture("good")));
  CHECK(contains(msg, "fixture-constant"));
  // The first registration stays.
  CHECK(registry.find(sfx::PluginKind::measuring, "fixture-constant")->descriptor.version == "1.0.0");
}

TEST_CASE("a library the dynamic loader rejects is reported with the loader's text", "[registry]") {
  sfx::PluginRegistry registry;
  const std::string msg = load_error(registry, fixture("unloadable"));
  CHECK(contains(msg, fixture("unloadable")));
  CHECK(contains(msg, "sfx_fixture_symbol_that_does_not_exist"));
  CHECK(contains(msg, "undefined symbol"));
  // A C++ symbol is named as the programmer wrote it, with the mangled form after it.
  const std::string cpp = load_error(registry, fixture("unloadable_cpp"));
  CHECK(contains(cpp, "sfx_fixture_missing_helper(double) (_Z26sfx_fixture_missing_helperd)"));
}

TEST_CASE("a shared library without the sfx entry is reported", "[registry]") {
  sfx::PluginRegistry registry;
  const std::string msg = load_error(registry, fixture("no_entry"));
  CHECK(contains(msg, "not an sfx plugin library"));
  CHECK(contains(msg, "sfx_plugin_info"));
}

TEST_CASE("a plugin whose schema contradicts itself is refused", "[registry]") {
  sfx::PluginRegistry registry;
  const std::string msg = load_error(registry, fixture("bad_descriptor"));
  CHECK(contains(msg, "fixture-bad"));
  CHECK(contains(msg, "parameter 'k'"));
}

TEST_CASE("a missing file is reported, not a crash", "[registry]") {
  sfx::PluginRegistry registry;
  const std::string msg = load_error(registry, "/nonexistent/plugin.so");
  CHECK(contains(msg, "/nonexistent/plugin.so"));
  CHECK(contains(msg, "cannot be loaded"));
  // The loader's own words, not Boost's wrapper and its stray errno text.
  CHECK(contains(msg, "No such file or directory"));
  CHECK_FALSE(contains(msg, "Bad file descriptor"));
  CHECK_FALSE(contains(msg, "boost::dll"));
}

TEST_CASE("directory discovery loads the good libraries and reports each bad one", "[registry]") {
  const auto dir =
      folder_with({"bad_descriptor", "duplicate", "good", "no_entry", "unloadable", "wrong_abi", "wrong_api"}, "mixed");
  sfx::PluginRegistry registry;
  registry.load_directory(dir);
  // duplicate.so sorts before good.so, so it wins the name and good.so is the one refused.
  CHECK(registry.find(sfx::PluginKind::measuring, "fixture-constant") != nullptr);
  CHECK(registry.find(sfx::PluginKind::measuring, "fixture-constant")->descriptor.version == "9.0.0");
  // good.so's registration is all-or-nothing: its distance is not half-registered.
  CHECK(registry.find(sfx::PluginKind::distance, "fixture-zero") == nullptr);
  REQUIRE(registry.problems().size() == 6);
  for (const auto& p : registry.problems()) CHECK(contains(p.message, p.path));
  boost::filesystem::remove_all(dir);
}

TEST_CASE("SFX_PLUGIN_PATH is searched, colon-separated", "[registry]") {
  const auto a = folder_with({"good"}, "env-a");
  const auto b = folder_with({"wrong_api"}, "env-b");
  ::setenv("SFX_PLUGIN_PATH", (a + "::" + b).c_str(), 1);
  auto paths = sfx::PluginRegistry::default_search_paths();
  ::unsetenv("SFX_PLUGIN_PATH");
  REQUIRE(paths.size() == 3);  // built-in folder, a, b
  CHECK(paths[1] == a);
  CHECK(paths[2] == b);
  sfx::PluginRegistry registry;
  for (const auto& p : paths) registry.load_directory(p);
  CHECK(registry.find(sfx::PluginKind::distance, "fixture-zero") != nullptr);
  CHECK(registry.problems().size() == 1);

  // A folder that does not exist, or a library file where a folder belongs, is reported.
  const std::string file = a + "/good.so";
  ::setenv("SFX_PLUGIN_PATH", (a + ":" + a + "/missing:" + file).c_str(), 1);
  sfx::PluginRegistry defaults;
  defaults.load_default_paths();
  ::unsetenv("SFX_PLUGIN_PATH");
  CHECK(defaults.find(sfx::PluginKind::distance, "fixture-zero") != nullptr);
  std::vector<std::string> messages;
  for (const auto& p : defaults.problems()) messages.push_back(p.message);
  REQUIRE(messages.size() == 2);
  CHECK(messages[0] == "SFX_PLUGIN_PATH names '" + a + "/missing', which does not exist");
  CHECK(messages[1] == "SFX_PLUGIN_PATH names '" + file + "', which is not a folder; list the folder that holds it");
  boost::filesystem::remove_all(a);
  boost::filesystem::remove_all(b);
}

TEST_CASE("unknown plugin names get close suggestions and the kind mix-up is named", "[registry]") {
  sfx::PluginRegistry registry;
  registry.load_library(fixture("good"));
  try {
    registry.get(sfx::PluginKind::measuring, "fixture-constnt");
    FAIL("expected ConfigError");
  } catch (const sfx::ConfigError& e) {
    CHECK(contains(e.what(), "unknown measuring plugin 'fixture-constnt'"));
    CHECK(contains(e.what(), "did you mean fixture-constant?"));
  }
  try {
    registry.get(sfx::PluginKind::mapping, "fixture-zero");
    FAIL("expected ConfigError");
  } catch (const sfx::ConfigError& e) {
    CHECK(contains(e.what(), "'fixture-zero' is a distance plugin"));
  }
}

TEST_CASE("the built-in plugin files load and match the statically linked plugins", "[registry]") {
  sfx::PluginRegistry shared;
  shared.load_directory(SFX_PLUGIN_BUILD_DIR);
  for (const auto& p : shared.problems()) FAIL_CHECK(p.message);
  sfx::PluginRegistry linked;
  linked.add_static(&sfx::testing::register_builtin_plugins);
  REQUIRE(shared.plugins().size() == linked.plugins().size());
  for (std::size_t i = 0; i < shared.plugins().size(); ++i) {
    const auto& a = shared.plugins()[i]->descriptor;
    const auto& b = linked.plugins()[i]->descriptor;
    CHECK(a.name == b.name);
    CHECK(a.kind() == b.kind());
    CHECK(a.version == b.version);
    CHECK(a.params.size() == b.params.size());
    // Each plugin's file is named after it, in the plugin folder.
    CHECK(shared.plugins()[i]->library_path == std::string(SFX_PLUGIN_BUILD_DIR) + "/" + a.name + ".so");
    // One plugin per built-in library, whose version is stated once (SFX_PLUGIN_LIBRARY's).
    CHECK(a.version == shared.plugins()[i]->library_version);
  }
}

namespace {

// Registers one measuring plugin with the given version and single parameter, through add_static.
std::string registration_error(const std::string& version, const sfx::ParamSpec& spec) {
  static std::string s_version;
  static std::vector<sfx::ParamSpec> s_params;
  s_version = version;
  s_params = {spec};
  sfx::PluginRegistry registry;
  try {
    registry.add_static([](sfx::Registrar& r) {
      r.add(sfx::make_measuring_plugin<ReadsUndeclared>({"checked", s_version, "test fixture", "", s_params}));
    });
  } catch (const sfx::PluginError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("registration names what is wrong with a version, a range or a choice list", "[registry]") {
  const auto ok = sfx::ParamSpec::real("a", 0.5, 0.0, 1.0, "a");
  CHECK(registration_error("1.0.0", ok).empty());
  CHECK(registration_error("2.10.3-rc.1", ok).empty());
  CHECK(contains(registration_error("v1", ok), "version 'v1' is not of the form MAJOR.MINOR.PATCH"));
  CHECK(contains(registration_error("1.0", ok), "version '1.0'"));
  CHECK(contains(registration_error("1.0.0", sfx::ParamSpec::real("a", 0.5, 2.0, 1.0, "a")),
                 "parameter 'a': its range is empty (min 2 > max 1)"));
  CHECK(contains(registration_error("1.0.0", sfx::ParamSpec::choice("m", "x", {}, "m")),
                 "a choice parameter needs at least one choice"));
  CHECK(contains(registration_error("1.0.0", sfx::ParamSpec::choice("m", "x", {"x", "y", "x"}, "m")),
                 "lists a choice twice"));
  CHECK(contains(registration_error("1.0.0", sfx::ParamSpec::choice("m", "z", {"x", "y"}, "m")),
                 "its default does not match"));
}
