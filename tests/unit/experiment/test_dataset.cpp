// Class files: CSV and Princeton Shape Benchmark .cla, filters, distractors, errors with lines.
#include <catch2/catch.hpp>

#include <fstream>

#include <boost/filesystem.hpp>

#include <sfx/experiment/dataset.hpp>

#include "support/temp_dir.hpp"

namespace fs = boost::filesystem;
using Catch::Matchers::Contains;

namespace {

sfx::DatasetConfig config_for(const fs::path& dir, const std::string& classes) {
  sfx::DatasetConfig c;
  c.root = dir.string();
  c.classes = (dir / classes).string();
  return c;
}

std::string error_of(const sfx::DatasetConfig& c) {
  try {
    sfx::load_dataset(c);
  } catch (const sfx::ConfigError& e) {  // the class file is configuration: its content, paths and filters
    return e.what();
  }
  return "";
}

// Writes `content` to dir/name and returns the error of loading it as the class file ("" if none).
std::string error_of_file(const fs::path& dir, const std::string& name, const std::string& content) {
  std::ofstream((dir / name).string()) << content;
  return error_of(config_for(dir, name));
}

}  // namespace

TEST_CASE("CSV class files: order, classes, distractors, filters", "[classes]") {
  const sfx::testing::TempDir dir_scratch("dataset-csv");
  const fs::path dir = dir_scratch.path();
  std::ofstream(dir.string() + "/c.csv")
      << "file,class\n# comment\na.off,cat\nb.off,dog\nc.off,cat\nd.off,\ne.off,dog\nf.off,cat\n";
  auto c = config_for(dir, "c.csv");
  auto ds = sfx::load_dataset(c);
  REQUIRE(ds.models.size() == 6);
  CHECK(ds.class_names == std::vector<std::string>{"cat", "dog"});
  CHECK(ds.models[0].path == (dir / "a.off").string());
  CHECK(ds.models[1].label == 1);
  CHECK(ds.models[3].label == -1);  // empty class: a distractor

  c.max_per_class = 2;
  CHECK(sfx::load_dataset(c).models.size() == 5);  // f.off is the third cat
  c.max_per_class = 0;
  c.include_classes = {"dog"};
  auto dogs = sfx::load_dataset(c);
  REQUIRE(dogs.models.size() == 3);  // two dogs and the distractor
  CHECK(dogs.class_names == std::vector<std::string>{"dog"});
  c.include_classes = {"cat"};
  c.distractor_classes = {"dog"};
  c.distractors_per_class = 1;
  auto mixed = sfx::load_dataset(c);
  REQUIRE(mixed.models.size() == 5);  // 3 cats, d.off, the first dog as a distractor
  CHECK(mixed.models[1].name == "b.off");
  CHECK(mixed.models[1].label == -1);
  CHECK(mixed.models[1].source_class == "dog");  // kept for the outputs
  CHECK(mixed.models[2].source_class.empty());   // c.off, a cat
  CHECK(mixed.models[3].source_class.empty());   // d.off has no class at all
  CHECK(mixed.class_names == std::vector<std::string>{"cat"});
  c.include_classes = {"cat", "dog"};  // dog both queried and a distractor: refused
  CHECK_THAT(error_of(c),
             Contains("class 'dog' is in dataset.distractors.classes and also in dataset.include_classes"));
  fs::remove_all(dir);
}

TEST_CASE("CSV errors name the file and line", "[classes]") {
  const sfx::testing::TempDir dir_scratch("dataset-csv-bad");
  const fs::path dir = dir_scratch.path();
  std::ofstream(dir.string() + "/c.csv") << "file,class\na.off,cat\nb.off\n";
  CHECK_THAT(error_of(config_for(dir, "c.csv")), Contains("c.csv:3: expected 'file,class', found 'b.off'"));
  std::ofstream(dir.string() + "/d.csv") << "file,class\na.off,cat\na.off,dog\n";
  CHECK_THAT(error_of(config_for(dir, "d.csv")),
             Contains("d.csv:3: model 'a.off' (class 'dog') is listed twice; first at ") &&
                 Contains("d.csv:2 as 'a.off' (class 'cat')"));
  // The same mesh under another spelling, or through a link, is the same model.
  std::ofstream(dir.string() + "/e.csv") << "file,class\ncup/1.off,cup\n./cup/../cup/1.off,cup\n";
  CHECK_THAT(error_of(config_for(dir, "e.csv")),
             Contains("e.csv:3: model './cup/../cup/1.off' (class 'cup') is the same file as 'cup/1.off'") &&
                 Contains("e.csv:2"));
  fs::create_directories(dir / "cup");
  std::ofstream((dir / "cup" / "1.off").string()) << "OFF\n";
  fs::create_symlink("1.off", dir / "cup" / "alias.off");
  std::ofstream(dir.string() + "/f.csv") << "file,class\ncup/1.off,cup\ncup/alias.off,cup\n";
  CHECK_THAT(error_of(config_for(dir, "f.csv")),
             Contains("f.csv:3: model 'cup/alias.off'") && Contains("is the same file as"));
  CHECK_THAT(error_of(config_for(dir, "missing.csv")), Contains("missing.csv: class file not found"));
  auto c = config_for(dir, "d.csv");
  std::ofstream(dir.string() + "/d.csv") << "file,class\na.off,cat\n";
  c.include_classes = {"cta"};
  CHECK_THAT(error_of(c), Contains("class filter names 'cta'"));
  fs::remove_all(dir);
}

TEST_CASE("CSV as spreadsheets save it: a byte-order mark, quoted fields", "[classes]") {
  const sfx::testing::TempDir dir_scratch("dataset-csv-excel");
  const fs::path dir = dir_scratch.path();
  std::ofstream(dir.string() + "/c.csv") << "\xEF\xBB\xBF"
                                            "file,class\r\n\"a.off\",cat\r\n \"b, \"\"2\"\".off\" , \"dog\"\r\n";
  const auto ds = sfx::load_dataset(config_for(dir, "c.csv"));
  REQUIRE(ds.models.size() == 2);  // the header was recognized behind the mark
  CHECK(ds.models[0].name == "a.off");
  CHECK(ds.models[1].name == "b, \"2\".off");
  CHECK(ds.class_names == std::vector<std::string>{"cat", "dog"});
  CHECK_THAT(error_of_file(dir, "open.csv", "file,class\n\"a.off,cat\n"),
             Contains("open.csv:2: a quoted field is not closed"));
  CHECK_THAT(error_of_file(dir, "after.csv", "file,class\n\"a.off\"x,cat\n"),
             Contains("after.csv:2: unexpected text after a quoted field: 'x,cat'"));
  CHECK_THAT(error_of_file(dir, "three.csv", "file,class\na.off,cat,\"x\"\n"),
             Contains("three.csv:2: expected two columns"));
}

TEST_CASE("a wrong dataset root or class path is a configuration error naming it", "[classes]") {
  const sfx::testing::TempDir dir_scratch("dataset-root");
  const fs::path dir = dir_scratch.path();
  std::ofstream(dir.string() + "/c.csv") << "file,class\na.off,cat\n";
  auto c = config_for(dir, "c.csv");
  c.root = (dir / "nowhere").string();
  CHECK_THROWS_MATCHES(
      sfx::load_dataset(c), sfx::ConfigError,
      Catch::Matchers::Message(c.root +
                               ": dataset folder not found (dataset.root); give the folder that holds the meshes"));
  c.root = (dir / "c.csv").string();
  CHECK_THAT(error_of(c), Contains("c.csv: dataset folder is a file"));
  c = config_for(dir, "c.csv");
  fs::create_directories(dir / "sub.csv");
  c.classes = (dir / "sub.csv").string();
  CHECK_THAT(error_of(c), Contains("sub.csv: class file is a folder"));
  CHECK_THROWS_AS(sfx::load_dataset(config_for(dir, "missing.csv")), sfx::ConfigError);
}

TEST_CASE("PSB .cla files resolve model ids to files under the root", "[classes]") {
  const sfx::testing::TempDir dir_scratch("dataset-cla");
  const fs::path dir = dir_scratch.path();
  fs::create_directories(dir / "db" / "0" / "m7");
  std::ofstream((dir / "db" / "0" / "m7" / "m7.off").string()) << "OFF\n";
  std::ofstream((dir / "12.off.gz").string()) << "";
  std::ofstream(dir.string() + "/test.cla") << "PSB 1\n\n2 3\n\nplane aircraft 2\n7\n12\n\nchair 0 1\n99\n";
  auto ds = sfx::load_dataset(config_for(dir, "test.cla"));
  REQUIRE(ds.models.size() == 3);
  CHECK(ds.class_names == std::vector<std::string>{"plane", "chair"});
  CHECK(ds.models[0].name == "7");
  CHECK(ds.models[0].path == (dir / "db" / "0" / "m7" / "m7.off").string());
  CHECK(ds.models[1].path == (dir / "12.off.gz").string());
  CHECK(ds.models[2].label == 1);
  CHECK_FALSE(fs::exists(ds.models[2].path));  // reported per model when the run reaches it

  std::ofstream(dir.string() + "/bad.cla") << "PSB 1\n1 2\nplane 0 two\n";
  CHECK_THAT(error_of(config_for(dir, "bad.cla")),
             Contains("bad.cla:3: expected the class's model count, found 'two'"));
  std::ofstream(dir.string() + "/short.cla") << "PSB 1\n1 2\nplane 0 2\n7\n";
  CHECK_THAT(error_of(config_for(dir, "short.cla")), Contains("truncated .cla file"));
  std::ofstream(dir.string() + "/notpsb.cla") << "hello\n";
  CHECK_THAT(error_of(config_for(dir, "notpsb.cla")), Contains("not a PSB .cla file"));
  fs::remove_all(dir);
}
