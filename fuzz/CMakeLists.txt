# libFuzzer targets (KANEDYN_FUZZ=ON, clang only; scripts/fuzz-smoke builds and runs them). The
# library is instrumented for coverage (fuzzer-no-link) next to KANEDYN_SANITIZE's sanitizers;
# each target links libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "KANEDYN_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()
target_compile_options(kanedyn PUBLIC -fsanitize=fuzzer-no-link)
foreach(name model loader scenario expression options escape)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE kanedyn)
  target_compile_definitions(fuzz_${name} PRIVATE KANEDYN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
