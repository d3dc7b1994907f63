# Google Benchmark binaries, one per stage and one end to end. bench/run drives them.
add_library(nanoplan_bench_instances STATIC instances.cpp)
target_link_libraries(nanoplan_bench_instances PUBLIC nanoplan::nanoplan)
target_include_directories(nanoplan_bench_instances PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
nanoplan_warnings(nanoplan_bench_instances)

foreach(name matching geometry planner)
  add_executable(bench_${name} bench_${name}.cpp)
  target_link_libraries(bench_${name} PRIVATE nanoplan_bench_instances benchmark::benchmark)
  set_target_properties(bench_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  target_compile_definitions(bench_${name} PRIVATE NANOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  nanoplan_warnings(bench_${name})
endforeach()

add_executable(make_assignment_instances make_assignment_instances.cpp)
target_link_libraries(make_assignment_instances PRIVATE nanoplan_bench_instances)
set_target_properties(make_assignment_instances PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
