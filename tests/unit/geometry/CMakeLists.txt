sfx_add_test(test_geometry SOURCES test_bounding.cpp test_mesh_geometry.cpp)
