# The libFuzzer targets (tests/fuzz/run_fuzz.sh builds them with clang and -DGRANUPRESS_FUZZ=ON):
# the scene parser, and the particle and bond file readers.
foreach(target fuzz_scene fuzz_csv)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE granupress_lib)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
