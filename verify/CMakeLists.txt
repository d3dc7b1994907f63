# The verifier shares the model and the reader with the planner and nothing else: exact
# rationals (GMP), none of the planner's C-space or path code.
nanoplan_library(verify SOURCES
  src/verify.cpp)
target_link_libraries(nanoplan_verify PUBLIC nanoplan_model PRIVATE PkgConfig::GMPXX)
