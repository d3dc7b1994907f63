# The bottom of the stack: plain values of the contract, their names and option table.
nanoplan_library(model SOURCES
  src/model.cpp
  src/names.cpp
  src/options.cpp)
