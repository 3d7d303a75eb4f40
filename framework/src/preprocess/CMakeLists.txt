# Preprocessing steps and degradations. One translation unit per heavy CGAL component (soup
# orientation, stitching, hole filling, corefinement, remeshing, Poisson) and one for the
# OpenMesh decimater.
target_sources(sfx PRIVATE
  catalogue.cpp
  preprocess.cpp
  point_cloud_io.cpp
  components.cpp
  merge_components.cpp
  merge_bridge.cpp
  degrade.cpp
  cgal_soup.cpp
  orient.cpp
  stitch.cpp
  fill_holes.cpp
  remesh.cpp
  poisson.cpp
  simplify.cpp)
# The decimater's observer interface is compiled into OpenMeshTools.
target_link_libraries(sfx PRIVATE OpenMeshTools)
