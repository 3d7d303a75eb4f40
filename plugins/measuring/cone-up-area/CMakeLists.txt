sfx_add_plugin(cone-up-area SOURCES cone_up_area.cpp)
