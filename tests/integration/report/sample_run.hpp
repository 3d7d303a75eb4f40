// A small, complete run assembled by hand from real libsfx pieces (matching distance, distance
// matrices, retrieval evaluation, results_json), to render reports without meshes or plugins.
#pragma once

#include <cstddef>

#include <nlohmann/json.hpp>

#include <sfx/experiment/experiment.hpp>
#include <sfx/run/pipeline.hpp>

namespace sfx::testing {

struct SampleRun {
  Experiment experiment;
  RunResult run;
  nlohmann::ordered_json results;  // exactly what `sfx run` hands to render_report
};

// 4 classes x `per_class` models plus one distractor; three descriptors whose size functions are
// the class's pattern perturbed by more and more noise; one failed model; one model with two
// cornerlines (so +inf distances); with `sweep`, a ranking on 2 training models per class and a
// combination of the best two. Class names hold '<', '&' and "</script>" to test escaping.
// With `descriptors` > 3, that many descriptors instead (a grid of mappings m0.. x measurings
// q0.. x the distances match and w1, noise growing along it), and with a sweep a second fusion
// of the best four, also listed as a descriptor of kind fusion: a run too big to draw every
// curve of.
SampleRun make_sample_run(bool sweep = true, std::size_t per_class = 5, std::size_t descriptors = 3);

}  // namespace sfx::testing
