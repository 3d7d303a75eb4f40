target_sources(sfx PRIVATE
  measures.cpp
  measures_bbox.cpp)
