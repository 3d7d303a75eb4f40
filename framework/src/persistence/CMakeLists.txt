# Size functions, their distances and file forms (paper §3, §5).
target_sources(sfx PRIVATE
  size_function.cpp
  diagram_io.cpp
  diagram_files.cpp
  diagram_points.cpp
  matching_distance.cpp
  hausdorff_distance.cpp
  wasserstein_distance.cpp
  auction.cpp
  distance_matrix.cpp)

# Hera (header-only) includes its own headers relative to its subfolders; only auction.cpp uses it.
find_path(SFX_HERA_INCLUDE_DIR NAMES hera/wasserstein/wasserstein.h REQUIRED)
set_source_files_properties(auction.cpp TARGET_DIRECTORY sfx PROPERTIES
  COMPILE_OPTIONS "-isystem;${SFX_HERA_INCLUDE_DIR}/hera/wasserstein")
