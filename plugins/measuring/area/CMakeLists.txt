sfx_add_plugin(area SOURCES area.cpp)
