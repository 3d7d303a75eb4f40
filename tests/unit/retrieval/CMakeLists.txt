sfx_add_test(test_retrieval SOURCES test_retrieval.cpp LABELS unit)
