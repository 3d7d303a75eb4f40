# Size functions, diagram I/O, distances and distance matrices; GUDHI and Hera (header-only)
# are the peers of the differential tests.
find_path(SFX_HERA_INCLUDE_DIR NAMES hera/wasserstein/wasserstein.h REQUIRED)
find_path(SFX_GUDHI_INCLUDE_DIR NAMES gudhi/Bottleneck.h REQUIRED)
sfx_add_test(test_persistence
  SOURCES test_size_function.cpp test_diagram_io.cpp test_distances.cpp test_distance_matrix.cpp
          test_matching_peers.cpp test_wasserstein_peers.cpp test_wasserstein_exact.cpp
  LIBRARIES CGAL::CGAL TBB::tbb ZLIB::ZLIB)  # zlib: the tests forge checksummed descriptors
target_include_directories(test_persistence SYSTEM PRIVATE "${SFX_GUDHI_INCLUDE_DIR}")
# Hera's Wasserstein headers include their siblings by bare name.
set_source_files_properties(test_wasserstein_peers.cpp test_wasserstein_exact.cpp PROPERTIES
  COMPILE_OPTIONS "-isystem;${SFX_HERA_INCLUDE_DIR}/hera/wasserstein")
# Hera's bottleneck headers include <boost/bind.hpp>, which otherwise prints a deprecation note.
target_compile_definitions(test_persistence PRIVATE BOOST_BIND_GLOBAL_PLACEHOLDERS)
# The peers' algorithms are header-only and run here on 10000 pairs: full speed.
sfx_test_full_optimization(test_matching_peers.cpp test_wasserstein_peers.cpp test_wasserstein_exact.cpp
                           test_size_function.cpp)
# Under the sanitizers the peers' own code is left uninstrumented (it is not what they check here,
# and instrumented it made the 10000-pair tests the slowest of the CI set); sfx's distances, in
# libsfx, stay instrumented. The shared Catch2 header was built with the sanitizer flags.
if(SFX_SANITIZE)
  set_property(SOURCE test_matching_peers.cpp test_wasserstein_peers.cpp test_wasserstein_exact.cpp APPEND PROPERTY
               COMPILE_OPTIONS -fno-sanitize=all)
  set_source_files_properties(test_matching_peers.cpp test_wasserstein_peers.cpp test_wasserstein_exact.cpp PROPERTIES
                              SKIP_PRECOMPILE_HEADERS ON)
endif()
