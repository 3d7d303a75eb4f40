sfx_add_plugin(radius-max SOURCES radius_max.cpp)
