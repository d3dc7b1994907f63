nanoplan_library(matching SOURCES
  src/hungarian.cpp
  src/bipartite.cpp)
