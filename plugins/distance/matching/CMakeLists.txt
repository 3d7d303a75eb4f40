sfx_add_plugin(matching SOURCES matching.cpp)
