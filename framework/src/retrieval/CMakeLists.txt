target_sources(sfx PRIVATE
  metrics.cpp
  retrieval.cpp)
