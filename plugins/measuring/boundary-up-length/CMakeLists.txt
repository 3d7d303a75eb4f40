sfx_add_plugin(boundary-up-length SOURCES boundary_up_length.cpp)
