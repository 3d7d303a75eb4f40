sfx_add_plugin(hausdorff SOURCES hausdorff.cpp)
