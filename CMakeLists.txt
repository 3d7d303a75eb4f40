cmake_minimum_required(VERSION 3.24)
project(sfx VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Size functions for comparing and retrieving 3D shapes")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SFX_WERROR "Treat warnings as errors" OFF)
option(SFX_BUILD_TESTS "Build the test suite" ON)
option(SFX_BUILD_BENCH "Build the benchmarks" ON)
option(SFX_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
option(SFX_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; see scripts/fuzz.sh)" OFF)

include(GNUInstallDirs)
set(SFX_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/sfx/plugins")
# Build tree mirrors the install tree: bin/sfx finds ../lib/sfx/plugins in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/lib")
set(SFX_PLUGIN_OUTPUT_DIR "${PROJECT_BINARY_DIR}/lib/sfx/plugins")

add_compile_options(-Wall -Wextra)
if(SFX_WERROR)
  add_compile_options(-Werror)
endif()
if(SFX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC's flow analysis sees through the sanitizer instrumentation poorly: -Wmaybe-uninitialized
  # fires on <regex> and <functional> internals (GCC documents such false positives).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Boost 1.74 REQUIRED COMPONENTS program_options iostreams filesystem)
find_package(OpenMesh REQUIRED)
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(TBB REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

include(sdk/cmake/sfxPlugin.cmake)

add_subdirectory(framework)
add_subdirectory(plugins)

if(SFX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SFX_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SFX_BUILD_BENCH)
  add_subdirectory(bench)
endif()

add_subdirectory(sdk)
