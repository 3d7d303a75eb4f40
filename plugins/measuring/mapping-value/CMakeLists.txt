sfx_add_plugin(mapping-value SOURCES mapping_value.cpp)
