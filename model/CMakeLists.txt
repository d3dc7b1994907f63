# The bottom of the stack: plain values of the contract, their names, the option table, and the
# exact input-polygon predicates (a double filter with a GMP fallback, no geometry kernel).
nanoplan_library(model SOURCES
  src/model.cpp
  src/names.cpp
  src/options.cpp
  src/polygon.cpp
  src/warnings.cpp)
target_link_libraries(nanoplan_model PRIVATE PkgConfig::GMPXX)
