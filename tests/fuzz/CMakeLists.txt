# Two uses of the same fuzz entry points:
# - SFX_FUZZ=ON (clang, a build folder of its own, see scripts/fuzz.sh): libFuzzer targets, each
#   built from the few framework sources it exercises rather than from libsfx (no CGAL-heavy
#   geometry), so a clean build of all three takes a few minutes;
# - the normal build (added by tests/CMakeLists.txt): test_fuzz_replay runs every seed and every
#   regression input through the same entry points, linked against libsfx, in the test suite.
if(NOT SFX_FUZZ)
  sfx_add_test(test_fuzz_replay SOURCES test_fuzz_replay.cpp fuzz_mesh.cpp fuzz_diagram.cpp fuzz_experiment.cpp
               LIBRARIES ZLIB::ZLIB)
  foreach(t mesh diagram experiment)
    set_source_files_properties(fuzz_${t}.cpp PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=sfx_fuzz_${t}_entry)
  endforeach()
  target_compile_definitions(test_fuzz_replay PRIVATE SFX_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  return()
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SFX_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "in a separate build folder (scripts/fuzz.sh does this)")
endif()

set(src "${PROJECT_SOURCE_DIR}/framework/src")
set(sfx_fuzz_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

# sfx_fuzz_sources(NAME SOURCES ... LIBRARIES ...): the framework sources behind one target,
# instrumented for coverage (fuzzer-no-link) and the sanitizers.
function(sfx_fuzz_sources name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC "${PROJECT_SOURCE_DIR}/sdk/include"
                             "${PROJECT_SOURCE_DIR}/framework/include" PRIVATE "${src}")
  target_compile_options(${name} PUBLIC ${sfx_fuzz_flags} -fsanitize=fuzzer-no-link)
  target_compile_definitions(${name} PRIVATE SFX_PLUGIN_INSTALL_DIR="${SFX_PLUGIN_INSTALL_DIR}")
  target_link_libraries(${name} PUBLIC Boost::headers ${ARG_LIBRARIES})
endfunction()

function(sfx_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBRARIES" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

sfx_fuzz_sources(sfx_fuzz_mesh
  SOURCES ${src}/mesh/mesh_io.cpp ${src}/mesh/read_obj.cpp ${src}/mesh/read_off.cpp ${src}/mesh/read_ply.cpp
          ${src}/mesh/read_stl.cpp ${src}/mesh/repair.cpp ${src}/mesh/triangulate.cpp ${src}/mesh/validate.cpp
          ${src}/geometry/bounding.cpp
  LIBRARIES OpenMeshCore CGAL::CGAL ZLIB::ZLIB xxHash::xxhash)
sfx_fuzz_sources(sfx_fuzz_diagram
  SOURCES ${src}/persistence/diagram_io.cpp ${src}/persistence/size_function.cpp
  LIBRARIES ZLIB::ZLIB)
sfx_fuzz_sources(sfx_fuzz_experiment
  SOURCES ${src}/experiment/config.cpp ${src}/experiment/resolve.cpp ${src}/experiment/sampling.cpp ${src}/experiment/steps.cpp
          ${src}/preprocess/catalogue.cpp ${src}/core/registry.cpp ${src}/core/params.cpp ${src}/core/plugin_kind.cpp
          ${src}/retrieval/metrics.cpp
          ${src}/core/text.cpp ${src}/core/skeletal_graph.cpp
  LIBRARIES yaml-cpp Boost::filesystem ${CMAKE_DL_LIBS})

sfx_add_fuzz_target(fuzz_mesh LIBRARIES sfx_fuzz_mesh)
sfx_add_fuzz_target(fuzz_diagram LIBRARIES sfx_fuzz_diagram)
sfx_add_fuzz_target(fuzz_experiment LIBRARIES sfx_fuzz_experiment)
add_custom_target(fuzz_all DEPENDS fuzz_mesh fuzz_diagram fuzz_experiment)
