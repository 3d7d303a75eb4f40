// A collection of models with their classes: a folder plus a class file, either CSV (`file,class`,
// paths relative to the folder; an empty class marks a distractor) or the Princeton Shape
// Benchmark's .cla format (model ids resolved to files m<id>.* / <id>.* under the folder).
#pragma once

#include <string>
#include <vector>

#include <sfx/experiment/experiment.hpp>

namespace sfx {

struct Model {
  std::string name;          // as written in the class file (stable id used in outputs)
  std::string path;          // absolute file path
  int label = -1;            // index into Dataset::class_names; -1 = distractor (ranked, never a query)
  std::string source_class;  // a distractor's class in the class file (dataset.distractors.classes), else ""
};

struct Dataset {
  std::string root;
  std::vector<Model> models;             // class-file order, filters applied
  std::vector<std::string> class_names;  // order of first appearance
};

// Throws DataError naming the class file and line on malformed input; missing model files are
// not errors here (they are reported per model when the run reaches them).
Dataset load_dataset(const DatasetConfig& config);

}  // namespace sfx
