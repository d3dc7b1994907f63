find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(nanoplan_tests
  geometry/cspace_test.cpp)
target_link_libraries(nanoplan_tests PRIVATE nanoplan::nanoplan GTest::gtest_main)
target_compile_definitions(nanoplan_tests PRIVATE
  NANOPLAN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  NANOPLAN_SHARED_SCENES="${PROJECT_SOURCE_DIR}/../shared/scenes"
  NANOPLAN_BINARY="$<TARGET_FILE:nanoplan_cli>")
nanoplan_warnings(nanoplan_tests)
gtest_discover_tests(nanoplan_tests DISCOVERY_TIMEOUT 60)
