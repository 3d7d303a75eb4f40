# libsfx: the framework (algorithms, registry, experiments). Each concern's folder under src/
# adds its own sources to this target.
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
target_link_libraries(sfx
  PUBLIC Boost::headers
  PRIVATE Boost::filesystem Boost::iostreams OpenMeshCore CGAL::CGAL Eigen3::Eigen
          yaml-cpp nlohmann_json::nlohmann_json TBB::tbb SQLite::SQLite3 ZLIB::ZLIB ${CMAKE_DL_LIBS})
target_compile_definitions(sfx PRIVATE SFX_PLUGIN_INSTALL_DIR="${SFX_PLUGIN_INSTALL_DIR}")

foreach(concern core mesh geometry geodesic graph measures persistence retrieval cache report synth preprocess experiment)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/${concern}/CMakeLists.txt")
    add_subdirectory(src/${concern})
  endif()
endforeach()

# Under SFX_SANITIZE, UBSan's pointer checks (null, alignment, object-size, vptr) on every
# dereference inside CGAL's templates more than double those units' compile time
# (preprocess/fill_holes.cpp at -O1: 77 s with them, 37 s without, 33 s with ASan alone). ASan
# still checks every access there and the rest of UBSan (overflow, shifts, bounds, casts) stays.
# The units are recognized by what they include, so a new CGAL unit needs no list.
if(SFX_SANITIZE)
  get_target_property(_sfx_sources sfx SOURCES)
  foreach(_src IN LISTS _sfx_sources)
    if(_src MATCHES "\\.cpp$" AND EXISTS "${_src}")  # generated sources (report assets) come later
      file(STRINGS "${_src}" _cgal REGEX "#include (<CGAL/|\"geodesic/cgal_mesh\\.hpp\"|\"preprocess/cgal_soup\\.hpp\")")
      if(_cgal)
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
