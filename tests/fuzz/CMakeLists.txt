# The libFuzzer target (tests/fuzz/run_fuzz.sh builds it with clang and -DGRANUPRESS_FUZZ=ON).
add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE granupress_lib)
target_compile_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
