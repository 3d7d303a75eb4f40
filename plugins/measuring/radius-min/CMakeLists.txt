sfx_add_plugin(radius-min SOURCES radius_min.cpp)
