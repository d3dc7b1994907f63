# `nanoplan generate`'s layouts: reproducible scenes for tests, benchmarks and users.
nanoplan_library(scenes SOURCES
  src/generate.cpp
  src/degenerate.cpp)
target_link_libraries(nanoplan_scenes PUBLIC nanoplan_model nanoplan_geometry)
