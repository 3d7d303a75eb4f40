target_sources(sfx PRIVATE
  params.cpp
  plugin_kind.cpp
  skeletal_graph.cpp
  text.cpp)
