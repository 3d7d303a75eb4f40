# Matching and Wasserstein distances, size functions and distance matrices: sfx beside Hera and
# GUDHI, on random diagrams and on size graphs of real SHREC meshes.
find_path(SFX_HERA_INCLUDE_DIR NAMES hera/bottleneck/bottleneck.h REQUIRED)
find_path(SFX_GUDHI_INCLUDE_DIR NAMES gudhi/Bottleneck.h REQUIRED)
add_executable(bench_distances bench_distances.cpp peers.cpp peers_wasserstein.cpp)
sfx_bench_uses_plugins(bench_distances)
target_link_libraries(bench_distances PRIVATE CGAL::CGAL TBB::tbb)
target_include_directories(bench_distances SYSTEM PRIVATE "${SFX_HERA_INCLUDE_DIR}" "${SFX_GUDHI_INCLUDE_DIR}")
# Hera's bottleneck headers include <boost/bind.hpp>, which otherwise prints a deprecation note.
target_compile_definitions(bench_distances PRIVATE BOOST_BIND_GLOBAL_PLACEHOLDERS)
# Hera's Wasserstein headers include their siblings by bare name.
set_source_files_properties(peers_wasserstein.cpp PROPERTIES
  COMPILE_OPTIONS "-isystem;${SFX_HERA_INCLUDE_DIR}/hera/wasserstein")
sfx_bench_smoke(bench_distances)
