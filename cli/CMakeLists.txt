add_executable(edgebench
  main.cpp
  cmd_tokenize.cpp
  cmd_detokenize.cpp
  cmd_stats.cpp
  cmd_prep.cpp
  cmd_eval.cpp
  cmd_report.cpp
  cmd_render.cpp
)
target_link_libraries(edgebench PRIVATE edgebench_render edgebench_reports edgebench_eval edgebench_prep edgebench_metrics edgebench_tokenizer edgebench_core
  CLI11::CLI11 nlohmann_json::nlohmann_json)
