sfx_add_plugin(bbox-pair-2 SOURCES bbox_pair_2.cpp)
