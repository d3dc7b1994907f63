# The JSON contract on the model, and the `assign` matrix format of the matching module: no
# planner, no geometry kernel.
nanoplan_library(io SOURCES
  src/json.cpp
  src/json_writer.cpp
  src/strict_json.cpp
  src/matrix.cpp
  src/tables.cpp
  src/moves.cpp)
target_link_libraries(nanoplan_io PUBLIC nanoplan_model nanoplan_matching
                                  PRIVATE nlohmann_json::nlohmann_json)
