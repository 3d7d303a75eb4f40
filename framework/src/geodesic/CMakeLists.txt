# Geodesic distances (one translation unit per CGAL engine), sampling, f3 and feature points.
target_sources(sfx PRIVATE
  geodesic.cpp
  heat_backend.cpp
  exact_backend.cpp
  dijkstra_backend.cpp
  features.cpp)
