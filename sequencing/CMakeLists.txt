nanoplan_library(sequencing SOURCES
  src/precedence.cpp
  src/nearest_next.cpp
  src/travel.cpp
  src/improve.cpp)
target_link_libraries(nanoplan_sequencing PUBLIC nanoplan_matching)
