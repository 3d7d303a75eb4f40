# An sfx measuring-function plugin built out of tree against an installed sfx:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/sfx/prefix -DCMAKE_BUILD_TYPE=Release && cmake --build build
#   SFX_PLUGIN_PATH=$PWD/build sfx plugins --kind measuring
cmake_minimum_required(VERSION 3.24)
project(sfx_region_compactness LANGUAGES CXX)

find_package(sfx 0.1 REQUIRED)

# The plugin: one library, named after the plugin.
sfx_add_plugin(region-compactness SOURCES region_compactness.cpp)

# Its test: the same source linked statically, driven through sfx's own interfaces.
find_package(Catch2 2.13 QUIET)
if(NOT Catch2_FOUND)
  message(STATUS "Catch2 2.13 not found: the plugin's test is not built (apt install catch2)")
endif()
if(Catch2_FOUND)
  enable_testing()
  add_executable(test_region_compactness test_region_compactness.cpp region_compactness.cpp)
  target_link_libraries(test_region_compactness PRIVATE sfx::sfx Catch2::Catch2)
  add_test(NAME test_region_compactness COMMAND test_region_compactness)
endif()
