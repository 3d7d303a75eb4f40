# Matching distance, size functions and distance matrices: sfx beside Hera and GUDHI.
find_path(SFX_HERA_INCLUDE_DIR NAMES hera/bottleneck/bottleneck.h REQUIRED)
find_path(SFX_GUDHI_INCLUDE_DIR NAMES gudhi/Bottleneck.h REQUIRED)
add_executable(bench_distances bench_distances.cpp peers.cpp)
target_link_libraries(bench_distances PRIVATE sfx CGAL::CGAL TBB::tbb)
target_include_directories(bench_distances SYSTEM PRIVATE "${SFX_HERA_INCLUDE_DIR}" "${SFX_GUDHI_INCLUDE_DIR}")
add_test(NAME bench_distances_smoke COMMAND bench_distances --quick)
set_tests_properties(bench_distances_smoke PROPERTIES LABELS bench-smoke TIMEOUT 60)
# Hera's bottleneck headers include <boost/bind.hpp>, which otherwise prints a deprecation note.
target_compile_definitions(bench_distances PRIVATE BOOST_BIND_GLOBAL_PLACEHOLDERS)
