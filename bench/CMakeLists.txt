# Benchmarks: each folder owns a CMakeLists.txt. They are not tests; CI builds them and runs each
# once on a small input (label `bench-smoke`).
file(GLOB entries RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT entries)
foreach(entry IN LISTS entries)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${entry}/CMakeLists.txt")
    add_subdirectory(${entry})
  endif()
endforeach()
# bench/run_all.sh runs all of them and prints one table (see README).
