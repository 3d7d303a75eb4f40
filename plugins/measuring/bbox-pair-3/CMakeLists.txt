sfx_add_plugin(bbox-pair-3 SOURCES bbox_pair_3.cpp)
