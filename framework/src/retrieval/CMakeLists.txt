target_sources(sfx PRIVATE
  retrieval.cpp)
