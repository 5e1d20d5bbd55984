add_library(edgebench_tokenizer
  src/halfedge_mesh.cpp
  src/traversal.cpp
  src/traversal_opt.cpp
  src/detokenize_edgerunner.cpp
  src/amt.cpp
  src/naive.cpp
  src/patch_prepare.cpp
  src/patch_encode.cpp
  src/patch_grammar.cpp
  src/compact_encode.cpp
  src/compact_grammar.cpp
  src/grammar.cpp
  src/tokenizer.cpp
  src/triangle_set.cpp
  src/shape_signature.cpp
  src/token_file.cpp
)
target_include_directories(edgebench_tokenizer PUBLIC include PRIVATE src)
target_link_libraries(edgebench_tokenizer PUBLIC edgebench_core PRIVATE nlohmann_json::nlohmann_json)
