nanoplan_library(matching SOURCES
  src/hungarian.cpp
  src/sparse.cpp
  src/site_grid.cpp
  src/sparse_graph.cpp
  src/coarse_start.cpp
  src/bipartite.cpp)
# The certificate checks its rows on two threads.
target_link_libraries(nanoplan_matching PRIVATE Threads::Threads)
