# The pipeline, one file per stage of Planning(O, P, D) (see planner/src/planner.cpp).
nanoplan_library(planner SOURCES
  src/planner.cpp
  src/context.cpp
  src/eligibility.cpp
  src/direct_assignment.cpp
  src/detours.cpp
  src/detour_store.cpp
  src/repair.cpp
  src/reroute.cpp
  src/precedence.cpp
  src/cycles.cpp
  src/sequence.cpp
  src/chains.cpp
  src/lattice.cpp
  src/clearing.cpp
  src/report.cpp
  src/moves.cpp)
target_link_libraries(nanoplan_planner PUBLIC nanoplan_model nanoplan_geometry nanoplan_matching
                                              nanoplan_sequencing PRIVATE Threads::Threads)
