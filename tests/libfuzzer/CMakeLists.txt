# libFuzzer targets (issue 15, item 7), built only with -DEJTUNE_FUZZ=ON and clang: see
# scripts/fuzz.sh, which builds them in build-fuzz/ and runs each for a bounded time on the
# corpus in tests/fuzz/. The seeded mutation driver (tests/fuzz_mutation_test.cpp) is the CI part.
foreach(name arm_file_fuzzer urdf_fuzzer expression_fuzzer)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ejtune_model)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(rest_log_fuzzer rest_log_fuzzer.cpp)  # the log reader and the fit (issue 24)
target_link_libraries(rest_log_fuzzer PRIVATE ejtune_analysis)
target_link_options(rest_log_fuzzer PRIVATE -fsanitize=fuzzer)
