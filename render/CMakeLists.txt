# Pictures: SVG of scenes, C-spaces and plans, the paper's figure-1 stages (which run the
# planner, so the renderer sits above it), and the self-contained HTML viewer, whose page
# (src/viewer.html) is compiled in.
nanoplan_library(render SOURCES
  src/svg.cpp
  src/labels.cpp
  src/viewer.cpp)
target_link_libraries(nanoplan_render PUBLIC nanoplan_model nanoplan_planner nanoplan_verify
                                      PRIVATE nlohmann_json::nlohmann_json)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer.html NANOPLAN_VIEWER_PAGE)
configure_file(src/viewer_page.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_page.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS src/viewer.html)
target_include_directories(nanoplan_render PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
