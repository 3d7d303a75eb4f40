sfx_add_plugin(d2 SOURCES d2.cpp)
