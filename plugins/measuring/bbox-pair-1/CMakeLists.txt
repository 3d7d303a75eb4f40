sfx_add_plugin(bbox-pair-1 SOURCES bbox_pair_1.cpp)
