# libFuzzer targets (clang only): built when OMNINAV_FUZZ is on, by scripts/fuzz.
foreach(target fuzz_live_input fuzz_disparity_png fuzz_carmen)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE omninav::io)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_yaml fuzz_yaml.cc)
target_link_libraries(fuzz_yaml PRIVATE omninav::io omninav::sim)
target_link_options(fuzz_yaml PRIVATE -fsanitize=fuzzer)
