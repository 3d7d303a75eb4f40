target_sources(sfx PRIVATE
  mesh_io.cpp
  read_obj.cpp
  read_off.cpp
  read_ply.cpp
  read_stl.cpp
  repair.cpp
  triangulate.cpp
  validate.cpp
  write_mesh.cpp)
