target_sources(sfx PRIVATE
  config.cpp)
