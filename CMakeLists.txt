cmake_minimum_required(VERSION 3.20)
project(nanoplan VERSION 0.1.0 DESCRIPTION "Assembly planning for 2-D patterns of pushed particles"
        LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(NANOPLAN_TOP_LEVEL ON)
else()
  set(NANOPLAN_TOP_LEVEL OFF)
endif()

option(NANOPLAN_BUILD_TESTS "Build the test suite" ${NANOPLAN_TOP_LEVEL})
option(NANOPLAN_BUILD_BENCH "Build the benchmarks" ${NANOPLAN_TOP_LEVEL})
option(NANOPLAN_BUILD_CLI "Build the nanoplan command" ${NANOPLAN_TOP_LEVEL})
option(NANOPLAN_PYTHON "Build the Python extension (needs pybind11)" ${NANOPLAN_TOP_LEVEL})
option(NANOPLAN_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(NANOPLAN_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(NANOPLAN_WERROR "Treat the project's warnings as errors (CI turns this on)" OFF)

# Release by default for a top-level build; a parent project's choice is never overridden.
if(NANOPLAN_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
include(cmake/nanoplan_helpers.cmake)
nanoplan_sanitizers()

find_package(CGAL REQUIRED)
find_package(Boost REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)  # the sequencing stage bounds the travel while it orders
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr)

add_subdirectory(model)
add_subdirectory(geometry)
add_subdirectory(matching)
add_subdirectory(sequencing)
add_subdirectory(planner)
add_subdirectory(scenes)
add_subdirectory(io)
add_subdirectory(render)
add_subdirectory(verify)

add_library(nanoplan INTERFACE)
add_library(nanoplan::nanoplan ALIAS nanoplan)
target_link_libraries(nanoplan INTERFACE nanoplan_model nanoplan_geometry nanoplan_matching nanoplan_sequencing
                                         nanoplan_planner nanoplan_scenes nanoplan_io
                                         nanoplan_render nanoplan_verify)
set_target_properties(nanoplan PROPERTIES EXPORT_NAME nanoplan)

if(NANOPLAN_PYTHON)
  add_subdirectory(python)
endif()
if(NANOPLAN_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  add_subdirectory(cli)
endif()
if(NANOPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NANOPLAN_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(NANOPLAN_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

include(CMakePackageConfigHelpers)
install(TARGETS nanoplan nanoplan_model nanoplan_geometry nanoplan_matching nanoplan_sequencing
                nanoplan_planner nanoplan_scenes nanoplan_io nanoplan_render nanoplan_verify
        EXPORT nanoplanTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(module model geometry matching sequencing planner scenes io render verify)
  install(DIRECTORY ${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(EXPORT nanoplanTargets NAMESPACE nanoplan:: FILE nanoplanTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nanoplan)
configure_package_config_file(cmake/nanoplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/nanoplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nanoplan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/nanoplanConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nanoplanConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/nanoplanConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nanoplan)
