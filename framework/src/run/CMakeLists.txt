# `sfx run`: the driver and its stages (stages.hpp), one file each, and the run's outputs.
target_sources(sfx PRIVATE
  dataset_stage.cpp
  descriptors.cpp
  evaluation.cpp
  fusion.cpp
  matrices.cpp
  outputs.cpp
  plan.cpp
  progress.cpp
  results_json.cpp
  robustness.cpp
  run.cpp
  sweep.cpp)
