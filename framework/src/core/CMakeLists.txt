target_sources(sfx PRIVATE
  params.cpp
  plugin_kind.cpp
  skeletal_graph.cpp
  registry.cpp
  text.cpp)
