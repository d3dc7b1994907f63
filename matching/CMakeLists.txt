nanoplan_library(matching SOURCES
  src/hungarian.cpp
  src/sparse.cpp
  src/site_grid.cpp
  src/sparse_graph.cpp
  src/coarse_start.cpp
  src/bipartite.cpp)
# The certificate checks its rows on two threads.
target_link_libraries(nanoplan_matching PRIVATE Threads::Threads)
# The sparse solver's hot loop (scan_row's relaxations) ran a sixth slower when an unrelated change
# moved augment() off a 64-byte boundary (the corridor of 2,000's second assignment: 5.1 s at
# one placement, 6.1 s at another, the same searches); aligning the file's functions to 64 bytes
# keeps it at the fast placement whatever else changes.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/sparse.cpp PROPERTIES COMPILE_OPTIONS "-falign-functions=64")
endif()
