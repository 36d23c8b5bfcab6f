# libFuzzer harnesses of the case loader (HYWAVE_BUILD_FUZZ=ON, clang; scripts/fuzz.sh runs them).
# The library is built with -fsanitize=fuzzer-no-link plus ASan and UBSan (top-level
# CMakeLists.txt); each harness links libFuzzer's main.
foreach(name fuzz_case_file fuzz_case_overrides)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE hywave::core)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
