// generate_dataset: the folder layout, classes.csv, every file readable by the project's own
// loader with its class's genus, model k reproducible from synth_model_seed.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <sfx/error.hpp>
#include <sfx/experiment/dataset.hpp>
#include <sfx/mesh/mesh_io.hpp>
#include <sfx/synth/synth.hpp>

#include "synth_test_support.hpp"

using namespace synth_test;
namespace fs = std::filesystem;

TEST_CASE("synth dataset: files, class file and loader agree", "[synth]") {
  ScratchDir dir;
  sfx::SynthOptions options;
  options.per_class = 2;
  options.seed = 9;
  options.target_faces = 1500;
  std::size_t calls = 0;
  const std::vector<sfx::SynthModel> models =
      sfx::generate_dataset(dir.path(), options, [&](const sfx::SynthModel&, std::size_t done, std::size_t total) {
        ++calls;
        CHECK(done == calls);
        CHECK(total == 12);
      });
  CHECK(calls == 12);
  REQUIRE(models.size() == 12);

  std::ostringstream expected_csv;
  expected_csv << "file,class\n";
  for (const sfx::SynthModel& m : models) expected_csv << m.file << "," << m.class_name << "\n";
  CHECK(read_file(dir.path() + "/classes.csv") == expected_csv.str());

  std::map<std::string, int> per_class;
  for (const sfx::SynthModel& m : models) {
    INFO(m.file);
    ++per_class[m.class_name];
    CHECK(m.file == m.class_name + "/" + m.class_name + "-" + std::to_string(per_class[m.class_name]) + ".off");
    CHECK(m.genus == sfx::synth_class_genus(m.class_name));
    // Through the loader every experiment uses (validation, orientation, normalization).
    const sfx::TriangleMesh mesh = sfx::load_mesh(dir.path() + "/" + m.file);
    CHECK(euler_characteristic(mesh) == 2 - 2 * static_cast<long>(m.genus));
    CHECK(edge_components(mesh) == 1);
    CHECK(signed_volume(mesh) > 0);
  }
  CHECK(per_class.size() == 6);

  // Model k is generate_shape(class, synth_model_seed(seed, k)), written by write_mesh.
  const sfx::TriangleMesh again = sfx::generate_shape("teddy", sfx::synth_model_seed(9, 2), 1500);
  sfx::write_mesh(again, dir.path() + "/again.off");
  CHECK(read_file(dir.path() + "/again.off") == read_file(dir.path() + "/teddy/teddy-2.off"));

  // The dataset layer reads the class file as is.
  sfx::DatasetConfig config;
  config.root = dir.path();
  config.classes = dir.path() + "/classes.csv";
  const sfx::Dataset dataset = sfx::load_dataset(config);
  CHECK(dataset.models.size() == 12);
  CHECK(dataset.class_names == sfx::synth_classes());
}

TEST_CASE("synth dataset: the same seed writes the same bytes, another seed does not", "[synth]") {
  ScratchDir a, b, c;
  sfx::SynthOptions options;
  options.per_class = 1;
  options.target_faces = 1000;
  options.seed = 3;
  const auto ma = sfx::generate_dataset(a.path(), options);
  const auto mb = sfx::generate_dataset(b.path(), options);
  options.seed = 4;
  const auto mc = sfx::generate_dataset(c.path(), options);
  REQUIRE(ma.size() == 6);
  for (std::size_t i = 0; i < ma.size(); ++i) {
    INFO(ma[i].file);
    CHECK(ma[i].file == mb[i].file);
    const std::string fa = read_file(a.path() + "/" + ma[i].file);
    CHECK(fa == read_file(b.path() + "/" + mb[i].file));
    CHECK(fa != read_file(c.path() + "/" + mc[i].file));
  }
}

TEST_CASE("synth dataset: the default dataset is valid throughout", "[synth]") {
  // What `sfx synth --out DIR` writes with no options: 6 classes x 6 models of ~4000 faces.
  ScratchDir dir;
  const auto models = sfx::generate_dataset(dir.path(), sfx::SynthOptions{});
  REQUIRE(models.size() == 36);
  for (const sfx::SynthModel& m : models) {
    INFO(m.file);
    const sfx::TriangleMesh mesh = sfx::load_mesh(dir.path() + "/" + m.file);
    CHECK(euler_characteristic(mesh) == 2 - 2 * static_cast<long>(m.genus));
    CHECK(mesh.face_count() >= 2000);
    CHECK(mesh.face_count() <= 8000);
  }
}

TEST_CASE("synth dataset: bad options and unwritable folders get specific errors", "[synth]") {
  ScratchDir dir;
  sfx::SynthOptions options;
  options.per_class = 0;
  CHECK_THAT(message_of<sfx::ConfigError>([&] { (void)sfx::generate_dataset(dir.path(), options); }),
             Catch::Matchers::Contains("per_class = 0"));
  options.per_class = 1;
  options.target_faces = 999;
  CHECK_THROWS_AS(sfx::generate_dataset(dir.path(), options), sfx::ConfigError);
  options.target_faces = 1000;
  CHECK_THROWS_AS(sfx::generate_dataset("", options), sfx::ConfigError);
  // A file where a class folder must go.
  std::ofstream(dir.path() + "/cup") << "not a folder";
  CHECK_THAT(message_of<sfx::Error>([&] { (void)sfx::generate_dataset(dir.path(), options); }),
             Catch::Matchers::Contains("cup") && Catch::Matchers::Contains("cannot create the folder"));
}
