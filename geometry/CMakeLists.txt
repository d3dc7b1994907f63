# CGAL stays inside this module and inside few translation units (each costs 10-30 s to build).
nanoplan_library(geometry SOURCES
  src/cspace.cpp
  src/query.cpp
  src/paths.cpp
  src/mesh_build.cpp
  src/mesh_search.cpp)
target_link_libraries(nanoplan_geometry PUBLIC nanoplan_model PRIVATE CGAL::CGAL Threads::Threads)
