target_sources(sfx PRIVATE
  config.cpp
  dataset.cpp
  outputs.cpp
  progress.cpp
  run.cpp
  steps.cpp)
