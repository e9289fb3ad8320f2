# libFuzzer targets: one program per reader of user bytes. Build with the
# `fuzz` preset (clang); run with scripts/fuzz.sh, which seeds them from the
# real data folders (geometries/, derivations/). Inputs that once misbehaved
# live in fuzz/regressions/<target>/ and are replayed by the test suite.
foreach(target geometry parts wrench_csv csv_stream)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE dualpeg_io)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
if(TARGET dualpeg_verify AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_derivation.cpp)
  add_executable(fuzz_derivation fuzz_derivation.cpp)
  target_link_libraries(fuzz_derivation PRIVATE dualpeg_verify)
  target_link_options(fuzz_derivation PRIVATE -fsanitize=fuzzer)
endif()
