add_executable(bench_tokenizer bench_tokenizer.cpp)
target_link_libraries(bench_tokenizer PRIVATE edgebench_metrics edgebench_testing benchmark::benchmark)
target_compile_definitions(bench_tokenizer PRIVATE EDGEBENCH_CORPUS="${PROJECT_SOURCE_DIR}/.cache/corpus")
