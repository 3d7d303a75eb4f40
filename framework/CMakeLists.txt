# libsfx: the framework (algorithms, registry, experiments). Each concern's folder under src/
# adds its own sources to this target.
# xxHash (Debian libxxhash-dev) for cache keys and content hashes: a private dependency, no
# installed header includes it.
find_path(SFX_XXHASH_INCLUDE_DIR xxhash.h)
find_library(SFX_XXHASH_LIBRARY NAMES xxhash)
if(NOT SFX_XXHASH_INCLUDE_DIR OR NOT SFX_XXHASH_LIBRARY)
  message(FATAL_ERROR "xxHash not found (xxhash.h and libxxhash): install libxxhash-dev (scripts/setup.sh does)")
endif()
if(NOT TARGET xxHash::xxhash)
  add_library(xxHash::xxhash UNKNOWN IMPORTED GLOBAL)
  set_target_properties(xxHash::xxhash PROPERTIES IMPORTED_LOCATION "${SFX_XXHASH_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${SFX_XXHASH_INCLUDE_DIR}")
endif()

add_library(sfx SHARED)
add_library(sfx::sfx ALIAS sfx)
set_target_properties(sfx PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME sfx)
target_include_directories(sfx PUBLIC
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sdk/include>"
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_include_directories(sfx PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
# Public: the headers use C++17 (std::variant, std::optional), Boost (plugin.hpp) and nlohmann/json
# (pipeline.hpp, report.hpp), so targets linking sfx::sfx get them too.
target_compile_features(sfx PUBLIC cxx_std_17)
target_link_libraries(sfx
  PUBLIC Boost::headers nlohmann_json::nlohmann_json
  PRIVATE Boost::filesystem Boost::iostreams OpenMeshCore CGAL::CGAL Eigen3::Eigen
          yaml-cpp TBB::tbb SQLite::SQLite3 ZLIB::ZLIB xxHash::xxhash ${CMAKE_DL_LIBS})
target_compile_definitions(sfx PRIVATE SFX_PLUGIN_INSTALL_DIR="${SFX_PLUGIN_INSTALL_DIR}")

foreach(concern core mesh geometry geodesic graph persistence retrieval cache report synth preprocess experiment run)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/${concern}/CMakeLists.txt")
    add_subdirectory(src/${concern})
  endif()
endforeach()

# Build economy: the CGAL units that only preprocess steps, the synthetic generator and the exact
# geodesic engine run (never the sweep's inner loops) are compiled at -O2 in Release builds: their
# templates compile ~25% faster than at -O3 (preprocess/merge_components.cpp: 72 s -> 53 s). Not
# under SFX_SANITIZE, whose -O1 already applies to everything.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT SFX_SANITIZE)
  foreach(_src IN ITEMS preprocess/merge_components.cpp preprocess/merge_bridge.cpp preprocess/poisson.cpp
                        preprocess/fill_holes.cpp preprocess/remesh.cpp preprocess/cgal_soup.cpp
                        preprocess/stitch.cpp preprocess/orient.cpp preprocess/simplify.cpp
                        synth/surface_mesher.cpp geodesic/exact_backend.cpp)
    set_property(SOURCE "src/${_src}" APPEND PROPERTY COMPILE_OPTIONS -O2)
  endforeach()
endif()

# Under SFX_SANITIZE, UBSan's pointer checks (null, alignment, object-size, vptr) on every
# dereference inside CGAL's templates more than double those units' compile time
# (preprocess/fill_holes.cpp at -O1: 77 s with them, 37 s without, 33 s with ASan alone). ASan
# still checks every access there and the rest of UBSan (overflow, shifts, bounds, casts) stays.
# The units are recognized by what they include, so a new CGAL unit needs no list.
#
# SFX_SANITIZE_CGAL_OBJECTS_FROM (CI): the CGAL units are not compiled at all; their objects are
# taken, uninstrumented, from that Release tree, built from the same checkout. They are 13 of
# ~50 units but 40% of the sanitizer build's compile time (1466 s CPU in all, at -O1; poisson.cpp
# and merge_components.cpp 95 s each). Mixing uninstrumented objects into an ASan build is
# supported: allocations everywhere are still tracked and every access in the other units is
# checked; accesses inside these units are not. scripts/sanitize.sh without the option
# instruments everything.
set(SFX_SANITIZE_CGAL_OBJECTS_FROM "" CACHE PATH
    "With SFX_SANITIZE: link the CGAL units' objects from this Release build tree instead of compiling them")
if(SFX_SANITIZE)
  get_target_property(_sfx_sources sfx SOURCES)
  file(RELATIVE_PATH _sfx_bin_rel "${PROJECT_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}")
  foreach(_src IN LISTS _sfx_sources)
    if(_src MATCHES "\\.cpp$" AND EXISTS "${_src}")  # generated sources (report assets) come later
      file(STRINGS "${_src}" _cgal REGEX "#include (<CGAL/|\"geodesic/cgal_mesh\\.hpp\"|\"preprocess/cgal_soup\\.hpp\")")
      if(_cgal AND SFX_SANITIZE_CGAL_OBJECTS_FROM)
        # The object path is CMake's layout for target sfx (Makefile and Ninja generators alike).
        file(RELATIVE_PATH _rel "${CMAKE_CURRENT_SOURCE_DIR}" "${_src}")
        set(_obj "${SFX_SANITIZE_CGAL_OBJECTS_FROM}/${_sfx_bin_rel}/CMakeFiles/sfx.dir/${_rel}.o")
        if(NOT EXISTS "${_obj}")
          message(FATAL_ERROR "SFX_SANITIZE_CGAL_OBJECTS_FROM: ${_obj} does not exist; build the Release tree "
                              "'${SFX_SANITIZE_CGAL_OBJECTS_FROM}' from this checkout first, or leave the option empty")
        elseif("${_src}" IS_NEWER_THAN "${_obj}")
          message(FATAL_ERROR "SFX_SANITIZE_CGAL_OBJECTS_FROM: ${_obj} is older than ${_src}; rebuild "
                              "'${SFX_SANITIZE_CGAL_OBJECTS_FROM}' first, or leave the option empty")
        endif()
        set_source_files_properties("${_src}" PROPERTIES HEADER_FILE_ONLY ON)  # listed, not compiled
        target_sources(sfx PRIVATE "${_obj}")
      elseif(_cgal)
        set_property(SOURCE "${_src}" APPEND PROPERTY COMPILE_OPTIONS -fno-sanitize=vptr,alignment,null,object-size)
      endif()
    endif()
  endforeach()
endif()

add_subdirectory(cli)

install(TARGETS sfx EXPORT sfxTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/sfx DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
