sfx_add_plugin(curvature-geodesic SOURCES curvature_geodesic.cpp)
