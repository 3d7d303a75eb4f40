sfx_add_test(test_graph SOURCES test_shapes.cpp test_skeleton.cpp test_skeleton_io.cpp)
sfx_add_test(test_graph_dataset SOURCES test_skeleton_dataset.cpp LABELS dataset)
