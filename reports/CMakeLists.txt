add_library(edgebench_reports src/table1.cpp src/compare.cpp src/eval_report.cpp src/svg.cpp)
target_include_directories(edgebench_reports PUBLIC include PRIVATE src)
target_link_libraries(edgebench_reports PUBLIC edgebench_metrics PRIVATE nlohmann_json::nlohmann_json)
