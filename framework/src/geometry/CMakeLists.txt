target_sources(sfx PRIVATE
  bounding.cpp
  bounding_obb.cpp
  mesh_context.cpp
  mesh_geometry.cpp)
