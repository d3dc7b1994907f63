nanoplan_library(io SOURCES
  src/json.cpp
  src/svg.cpp)
target_link_libraries(nanoplan_io PUBLIC nanoplan_model nanoplan_planner
                                  PRIVATE nlohmann_json::nlohmann_json)
