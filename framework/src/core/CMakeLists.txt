target_sources(sfx PRIVATE
  files.cpp
  params.cpp
  plugin_kind.cpp
  skeletal_graph.cpp
  registry.cpp
  text.cpp)
