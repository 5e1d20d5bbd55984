# The tokenizer tests (test_tokenizer, test_grammar, test_properties, test_golden, test_orient) link
# edgebench_testing alone: tokenizer + core. scripts/check-layers.py reads their link lines.
find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
find_package(ZLIB REQUIRED)
include(GoogleTest)

set(EDGEBENCH_GOLDEN "${PROJECT_SOURCE_DIR}/../shared/golden/dev-reference.jsonl.gz" CACHE FILEPATH
    "Reference token vectors of the public meto and AMT code (../shared/golden)")
set(EDGEBENCH_CORPUS "${PROJECT_SOURCE_DIR}/.cache/corpus" CACHE PATH "Development corpus (scripts/fetch-corpus.sh)")


function(edgebench_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE edgebench_testing GTest::gtest_main ${ARGN})
  target_compile_definitions(${name} PRIVATE
    EDGEBENCH_GOLDEN="${EDGEBENCH_GOLDEN}" EDGEBENCH_CORPUS="${EDGEBENCH_CORPUS}"
    EDGEBENCH_CLI="$<TARGET_FILE:edgebench>" EDGEBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT "RC_PARAMS=max_success=500")
endfunction()

edgebench_test(test_core edgebench_load)
edgebench_test(test_orient)
edgebench_test(test_tokenizer)
edgebench_test(test_grammar)
edgebench_test(test_patch_tokenizers)
edgebench_test(test_compact_tokenizer)
edgebench_test(test_properties rapidcheck)
edgebench_test(test_golden ZLIB::ZLIB nlohmann_json::nlohmann_json)
edgebench_test(test_corpus edgebench_metrics TBB::tbb)
edgebench_test(test_tokenizer_table)
target_compile_definitions(test_tokenizer_table PRIVATE EDGEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_tokenizer_table edgebench)
edgebench_test(test_cli edgebench_load nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE EDGEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli edgebench)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
edgebench_test(test_prep edgebench_prep nlohmann_json::nlohmann_json)
add_dependencies(test_prep edgebench)
edgebench_test(test_prep_metadata edgebench_prep nlohmann_json::nlohmann_json)
target_compile_definitions(test_prep_metadata PRIVATE EDGEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_prep_metadata edgebench)
edgebench_test(test_dedupe edgebench_prep nlohmann_json::nlohmann_json)
add_dependencies(test_dedupe edgebench)
edgebench_test(test_prep_safety edgebench_prep nlohmann_json::nlohmann_json)
target_compile_definitions(test_prep_safety PRIVATE EDGEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_prep_safety edgebench)

find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND AND TARGET edgebench_python)
  add_test(NAME python.bindings
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_bindings.py)
  set_tests_properties(python.bindings PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;EDGEBENCH_CLI=$<TARGET_FILE:edgebench>;EDGEBENCH_CORPUS=${EDGEBENCH_CORPUS};EDGEBENCH_GOLDEN=${EDGEBENCH_GOLDEN};EDGEBENCH_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
  # The metric presets against re-implementations of the published scripts (numpy + scipy).
  add_test(NAME python.presets_match_the_published_scripts
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_presets.py)
  set_tests_properties(python.presets_match_the_published_scripts PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;EDGEBENCH_CORPUS=${EDGEBENCH_CORPUS}")
  # Both import the edgebench module, so they exist only where it is built (not under --sanitize).
  add_test(NAME python.edgerunner_provider_reads_gobjaverse_tars
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_edgerunner_provider.py)
  set_tests_properties(python.edgerunner_provider_reads_gobjaverse_tars PROPERTIES TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;EDGEBENCH_CLI=$<TARGET_FILE:edgebench>;EDGEBENCH_CORPUS=${EDGEBENCH_CORPUS}")
  add_test(NAME python.patch_tokenizers_equal_the_public_code
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_patch_tokenizers.py)
  set_tests_properties(python.patch_tokenizers_equal_the_public_code PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
if(Python3_FOUND)
  # No upward include; the tokenizer-only tests link no assimp, meshoptimizer or Eigen.
  add_test(NAME structure.layers COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layers.py --build ${CMAKE_BINARY_DIR})
  # README's example block and PREP.md's development figures are what this code prints.
  add_test(NAME docs.figures_match_the_code
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/update-doc-figures.py --check
                   --cli $<TARGET_FILE:edgebench> --corpus ${EDGEBENCH_CORPUS})
  set_tests_properties(docs.figures_match_the_code PROPERTIES TIMEOUT 600)
  # eval-set's numbers against a numpy + scipy re-implementation of PointFlow's definitions.
  add_test(NAME python.set_metrics_match_pointflows_definitions
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_set_metrics.py)
  set_tests_properties(python.set_metrics_match_pointflows_definitions PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;EDGEBENCH_CLI=$<TARGET_FILE:edgebench>;EDGEBENCH_CORPUS=${EDGEBENCH_CORPUS}")
  add_test(NAME python.shards_read_with_tarfile_and_numpy
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_shards.py)
  set_tests_properties(python.shards_read_with_tarfile_and_numpy PROPERTIES TIMEOUT 600 ENVIRONMENT
    "EDGEBENCH_CLI=$<TARGET_FILE:edgebench>;EDGEBENCH_CORPUS=${EDGEBENCH_CORPUS};EDGEBENCH_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endif()
edgebench_test(test_metrics edgebench_metrics nlohmann_json::nlohmann_json)
edgebench_test(test_set_metrics edgebench_metrics TBB::tbb)
target_include_directories(test_set_metrics PRIVATE ${PROJECT_SOURCE_DIR}/metrics/src)  # CloudTree, white-box
add_dependencies(test_metrics edgebench)
edgebench_test(test_reports edgebench_reports nlohmann_json::nlohmann_json)
add_dependencies(test_reports edgebench)
edgebench_test(test_render edgebench_render PkgConfig::OIIO ZLIB::ZLIB nlohmann_json::nlohmann_json)
target_include_directories(test_render PRIVATE ${PROJECT_SOURCE_DIR}/render/src)  # the texture sampler, white-box
add_dependencies(test_render edgebench)
edgebench_test(test_render_studio edgebench_render)
target_include_directories(test_render_studio PRIVATE ${PROJECT_SOURCE_DIR}/render/src)  # the lattice and the lobe, white-box
add_dependencies(test_render_studio edgebench)
edgebench_test(test_gltf_variants edgebench_render nlohmann_json::nlohmann_json)
target_compile_definitions(test_gltf_variants PRIVATE EDGEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(test_gltf_variants PRIVATE ${PROJECT_SOURCE_DIR}/render/src)  # decode_image, white-box
