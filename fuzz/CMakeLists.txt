# libFuzzer targets (clang only): scripts/fuzz.sh TARGET SECONDS builds and runs them.
foreach(target fuzz_load fuzz_detokenize fuzz_shard fuzz_config fuzz_token_file fuzz_camera_json)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE edgebench_render edgebench_prep edgebench_tokenizer edgebench_batch)
endforeach()
