sfx_add_test(test_mesh
  SOURCES test_mesh_io.cpp test_parse_errors.cpp test_validation.cpp test_normalize.cpp test_dataset_sample.cpp
          mesh_test_support.cpp
  LIBRARIES Boost::iostreams)
sfx_add_test(test_mesh_dataset
  SOURCES test_dataset_all.cpp mesh_test_support.cpp
  LIBRARIES Boost::iostreams
  LABELS dataset)
