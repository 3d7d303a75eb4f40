sfx_add_plugin(boundary-down-length SOURCES boundary_down_length.cpp)
