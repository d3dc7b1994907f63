# Pictures: SVG of scenes, C-spaces and plans, and the paper's figure-1 stages (which run the
# planner, so the renderer sits above it).
nanoplan_library(render SOURCES
  src/svg.cpp)
target_link_libraries(nanoplan_render PUBLIC nanoplan_model nanoplan_planner)
