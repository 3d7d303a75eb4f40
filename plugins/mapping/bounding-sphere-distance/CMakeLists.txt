sfx_add_plugin(bounding-sphere-distance SOURCES bounding_sphere_distance.cpp)
