# libFuzzer targets (clang only): scripts/fuzz.sh TARGET SECONDS builds and runs them.
foreach(target fuzz_load fuzz_detokenize fuzz_shard fuzz_config fuzz_token_file fuzz_camera_json)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE edgebench_render edgebench_prep edgebench_tokenizer edgebench_batch)
endforeach()
# The glTF reader alone (white-box: load/src's private header), without assimp's importers.
add_executable(fuzz_gltf fuzz_gltf.cpp)
target_compile_options(fuzz_gltf PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_gltf PRIVATE -fsanitize=fuzzer)
target_include_directories(fuzz_gltf PRIVATE ${PROJECT_SOURCE_DIR}/load/src)
target_link_libraries(fuzz_gltf PRIVATE edgebench_load nlohmann_json::nlohmann_json)
