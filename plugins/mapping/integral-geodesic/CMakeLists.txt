sfx_add_plugin(integral-geodesic SOURCES integral_geodesic.cpp)
