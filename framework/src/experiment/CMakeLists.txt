# Experiment files: parsing (config.cpp), resolution against the plugins (resolve.cpp), datasets,
# preprocess/degrade step lists and seeded samples. The run itself is in ../run.
target_sources(sfx PRIVATE
  config.cpp
  dataset.cpp
  resolve.cpp
  sampling.cpp
  steps.cpp)
