sfx_add_plugin(barycenter-distance SOURCES barycenter_distance.cpp)
