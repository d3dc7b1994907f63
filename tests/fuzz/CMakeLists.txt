# libFuzzer targets; configure with CXX=clang++ and -DNANOPLAN_BUILD_FUZZ=ON (tools/run-tests does).
foreach(name scene_fuzzer assign_fuzzer)
  add_executable(${name} ${name}.cpp $<$<STREQUAL:${name},assign_fuzzer>:${PROJECT_SOURCE_DIR}/cli/assign_command.cpp>)
  target_link_libraries(${name} PRIVATE nanoplan::nanoplan)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()
target_link_libraries(assign_fuzzer PRIVATE nlohmann_json::nlohmann_json)
