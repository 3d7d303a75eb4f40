# Geodesics, feature points and the four mapping-function plugins (paper §4.2).
sfx_add_test(test_mapping
  SOURCES test_geodesic.cpp test_features.cpp test_mapping_plugins.cpp mapping_support.cpp
  LIBRARIES sfx_builtin_plugins)
# The heat backend held to CGAL's own Surface_mesh_geodesic_distances_3 (a CGAL-heavy TU of its own).
sfx_add_test(test_heat_backend
  SOURCES test_heat_backend.cpp mapping_support.cpp
  LIBRARIES sfx_builtin_plugins CGAL::CGAL Eigen3::Eigen)
# The same four functions on all 400 real meshes (one ctest per class).
sfx_add_test(test_mapping_dataset
  SOURCES test_mapping_dataset.cpp mapping_support.cpp
  LIBRARIES sfx_builtin_plugins
  LABELS dataset)
# The Laplace spectrum (sfx/laplace_spectrum.hpp) and the three spectral mapping plugins.
sfx_add_test(test_spectral
  SOURCES test_spectral.cpp mapping_support.cpp
  LIBRARIES sfx_builtin_plugins Eigen3::Eigen TBB::tbb)
