# Synthetic dataset generator. surface_mesher.cpp is the only CGAL translation unit.
target_sources(sfx PRIVATE
  implicit.cpp
  shapes.cpp
  surface_mesher.cpp
  synth.cpp)
