find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file, linking only the module under test and what it stands on (plus,
# above the geometry, the scene reader and the verifier as test tools), so that the linker checks
# the layering: a module calling above itself fails to link here. None of them includes CGAL.
function(nanoplan_test source)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/: oracles
  target_compile_definitions(${name} PRIVATE
    NANOPLAN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    NANOPLAN_SHARED_SCENES="${PROJECT_SOURCE_DIR}/../shared/scenes"
    NANOPLAN_BINARY="$<TARGET_FILE:nanoplan_cli>")
  nanoplan_warnings(${name})
  # The ctest TIMEOUT is the watchdog for hangs, not a timed assertion.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

nanoplan_test(model/model_test.cpp nanoplan::model)
nanoplan_test(model/polygon_test.cpp nanoplan::model PkgConfig::GMPXX)
nanoplan_test(geometry/cspace_test.cpp nanoplan::geometry)
nanoplan_test(geometry/mesh_search_test.cpp nanoplan::geometry nanoplan::scenes)
target_include_directories(mesh_search_test PRIVATE ${PROJECT_SOURCE_DIR}/geometry/src)  # Mesh::locate
nanoplan_test(geometry/oracle_test.cpp nanoplan::geometry nanoplan::scenes PkgConfig::GMPXX)
nanoplan_test(geometry/clearance_test.cpp nanoplan::geometry PkgConfig::GMPXX)
target_include_directories(clearance_test PRIVATE ${PROJECT_SOURCE_DIR}/geometry/src)  # private predicate
nanoplan_test(scenes/generate_test.cpp nanoplan::scenes)
nanoplan_test(matching/hungarian_test.cpp nanoplan::matching)
nanoplan_test(matching/sparse_test.cpp nanoplan::matching)
target_include_directories(sparse_test PRIVATE ${PROJECT_SOURCE_DIR}/matching/src)  # its grid
nanoplan_test(sequencing/precedence_test.cpp nanoplan::sequencing)
nanoplan_test(sequencing/improve_test.cpp nanoplan::sequencing)
nanoplan_test(io/json_test.cpp nanoplan::io nlohmann_json::nlohmann_json)
nanoplan_test(io/tables_test.cpp nanoplan::io)
nanoplan_test(verify/verify_test.cpp nanoplan::verify PkgConfig::GMPXX)
set(planner_tools nanoplan::planner nanoplan::scenes nanoplan::io nanoplan::verify)
nanoplan_test(planner/planner_test.cpp ${planner_tools})
nanoplan_test(planner/plan_digest_test.cpp ${planner_tools})
nanoplan_test(planner/stages_test.cpp ${planner_tools})
target_include_directories(stages_test PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)  # its stages
nanoplan_test(render/render_test.cpp nanoplan::render ${planner_tools} nlohmann_json::nlohmann_json)
nanoplan_test(cli/cli_test.cpp nanoplan::io)
add_dependencies(cli_test nanoplan_cli)
nanoplan_test(cli/loop_test.cpp nanoplan::io nlohmann_json::nlohmann_json)
add_dependencies(loop_test nanoplan_cli)

# The installed package works for a stand-alone consumer (find_package(nanoplan)).
add_test(NAME cmake_export_consumer
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
          -DBUILD_TYPE=$<CONFIG> -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/run.cmake)
set_tests_properties(cmake_export_consumer PROPERTIES TIMEOUT 900 LABELS slow)

# Degenerate scenes in process; degenerate_soak is the long run (not a test): see the README.
nanoplan_test(degenerate/degenerate_test.cpp ${planner_tools})
add_executable(degenerate_soak degenerate/degenerate_soak.cpp)
target_link_libraries(degenerate_soak PRIVATE ${planner_tools})
nanoplan_warnings(degenerate_soak)

# The Python package against its oracles (tests/python), with Debian's interpreter, numpy,
# scipy and pytest; the examples under examples/python run as part of it.
if(NANOPLAN_PYTHON)
  add_test(NAME python_tests
           COMMAND ${NANOPLAN_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;NANOPLAN_BINARY=$<TARGET_FILE:nanoplan_cli>"
    TIMEOUT 600)
endif()

# The README's lab walk-through (examples/lab/run) runs end to end and verifies its plans.
add_test(NAME lab_walkthrough
         COMMAND bash ${PROJECT_SOURCE_DIR}/examples/lab/run ${CMAKE_CURRENT_BINARY_DIR}/lab)
set_tests_properties(lab_walkthrough PROPERTIES ENVIRONMENT "NANOPLAN=$<TARGET_FILE:nanoplan_cli>")

# The HTML viewer in Debian's headless chromium: the state it reports at #step=K against the
# scene `nanoplan apply` replays; skipped, loudly, only where chromium is not installed.
add_test(NAME viewer_in_chromium
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_test.py
                 $<TARGET_FILE:nanoplan_cli> ${CMAKE_CURRENT_BINARY_DIR}/viewer)
set_tests_properties(viewer_in_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
