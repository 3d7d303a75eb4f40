sfx_add_plugin(radius-avg SOURCES radius_avg.cpp)
