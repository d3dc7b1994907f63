nanoplan_library(sequencing SOURCES
  src/precedence.cpp)
