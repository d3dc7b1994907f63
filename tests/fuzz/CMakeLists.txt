# libFuzzer targets; configure with CXX=clang++ and -DNANOPLAN_BUILD_FUZZ=ON (tools/run-tests does).
foreach(name scene_fuzzer assign_fuzzer degenerate_fuzzer)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()
target_link_libraries(scene_fuzzer PRIVATE nanoplan::planner nanoplan::io nanoplan::verify)
target_link_libraries(assign_fuzzer PRIVATE nanoplan::io nanoplan::matching)
target_link_libraries(degenerate_fuzzer PRIVATE nanoplan::planner nanoplan::scenes nanoplan::io
                                                nanoplan::verify)
