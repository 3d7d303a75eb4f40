target_sources(sfx PRIVATE
  cache_key.cpp
  descriptor_cache.cpp
  graph_codec.cpp)
