nanoplan_library(planner SOURCES
  src/planner.cpp
  src/generate.cpp
  src/sequence_plan.cpp)
target_link_libraries(nanoplan_planner PUBLIC nanoplan_model nanoplan_geometry nanoplan_matching
                                              nanoplan_sequencing)
