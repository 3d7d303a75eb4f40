sfx_add_plugin(spherical-harmonics SOURCES spherical_harmonics.cpp)
