target_sources(sfx PRIVATE
  level_partition.cpp
  skeleton.cpp
  skeleton_io.cpp)
