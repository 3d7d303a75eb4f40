# `sfx run`: parsing and resolving experiment files, and the run's stages (stages.hpp), one file each.
target_sources(sfx PRIVATE
  config.cpp
  dataset.cpp
  dataset_stage.cpp
  descriptors.cpp
  evaluation.cpp
  fusion.cpp
  matrices.cpp
  outputs.cpp
  plan.cpp
  progress.cpp
  resolve.cpp
  results_json.cpp
  robustness.cpp
  run.cpp
  sampling.cpp
  steps.cpp
  sweep.cpp)
