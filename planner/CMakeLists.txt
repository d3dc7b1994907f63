nanoplan_library(model SOURCES src/model.cpp)
target_include_directories(nanoplan_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/geometry/include>)

nanoplan_library(planner SOURCES
  src/planner.cpp
  src/generate.cpp
  src/sequence_plan.cpp)
target_link_libraries(nanoplan_planner PUBLIC nanoplan_model nanoplan_geometry nanoplan_matching
                                              nanoplan_sequencing)
