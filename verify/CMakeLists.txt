# The verifier stands on the model alone: exact rationals (GMP) and certified square roots
# (MPFR), none of the planner's C-space, path or cost code.
nanoplan_library(verify SOURCES
  src/verify.cpp)
target_link_libraries(nanoplan_verify PUBLIC nanoplan_model PRIVATE PkgConfig::GMPXX PkgConfig::MPFR)
