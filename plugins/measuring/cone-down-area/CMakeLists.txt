sfx_add_plugin(cone-down-area SOURCES cone_down_area.cpp)
