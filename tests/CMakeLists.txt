find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per module keeps rebuilds small; none of them includes CGAL.
set(NANOPLAN_TEST_SUITES
  geometry/cspace_test.cpp geometry/oracle_test.cpp
  matching/hungarian_test.cpp
  sequencing/precedence_test.cpp
  model/model_test.cpp
  io/json_test.cpp
  verify/verify_test.cpp
  planner/planner_test.cpp planner/plan_digest_test.cpp
  cli/cli_test.cpp)
foreach(source ${NANOPLAN_TEST_SUITES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE nanoplan::nanoplan GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    NANOPLAN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    NANOPLAN_SHARED_SCENES="${PROJECT_SOURCE_DIR}/../shared/scenes"
    NANOPLAN_BINARY="$<TARGET_FILE:nanoplan_cli>")
  nanoplan_warnings(${name})
  # The ctest TIMEOUT is the watchdog for hangs, not a timed assertion.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endforeach()
add_dependencies(cli_test nanoplan_cli)

# The installed package works for a stand-alone consumer (find_package(nanoplan)).
add_test(NAME cmake_export_consumer
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
          -DBUILD_TYPE=$<CONFIG> -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/run.cmake)
set_tests_properties(cmake_export_consumer PROPERTIES TIMEOUT 900 LABELS slow)
