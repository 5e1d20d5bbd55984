add_executable(edgebench
  main.cpp
  cmd_tokenize.cpp
  cmd_detokenize.cpp
  cmd_stats.cpp
  cmd_prep.cpp
  cmd_eval.cpp
  cmd_report.cpp
  cmd_render_forward.cpp
  run_app.cpp
  tokenizer_options.cpp
)
target_link_libraries(edgebench PRIVATE edgebench_reports edgebench_eval edgebench_prep edgebench_metrics edgebench_tokenizer edgebench_batch edgebench_load edgebench_core
  CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(edgebench-load-worker load_worker_main.cpp)
target_link_libraries(edgebench-load-worker PRIVATE edgebench_prep edgebench_load)
add_dependencies(edgebench edgebench-load-worker)

# `edgebench render` runs this binary: OpenImageIO's ~200 shared libraries stay out of the others' start-up.
add_executable(edgebench-render render_main.cpp cmd_render.cpp run_app.cpp)
target_link_libraries(edgebench-render PRIVATE edgebench_render CLI11::CLI11)
add_dependencies(edgebench edgebench-render)
