find_package(OpenMesh REQUIRED)
find_package(LibArchive REQUIRED)
find_package(tomlplusplus REQUIRED)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCRE2 REQUIRED IMPORTED_TARGET libpcre2-8)

add_library(edgebench_prep
  src/config.cpp
  src/filters.cpp
  src/status_table.cpp
  src/inputs.cpp
  src/augment.cpp
  src/decimate_openmesh.cpp
  src/process_input.cpp
  src/input_task.cpp
  src/pipeline.cpp
  src/merge.cpp
  src/journal.cpp
  src/output_folder.cpp
  src/verify.cpp
  src/duplicates.cpp
)
target_include_directories(edgebench_prep PUBLIC include PRIVATE src)
target_link_libraries(edgebench_prep PUBLIC edgebench_tokenizer edgebench_batch
  PRIVATE TBB::tbb nlohmann_json::nlohmann_json LibArchive::LibArchive OpenMeshCore OpenMeshTools tomlplusplus::tomlplusplus ${XXHASH_LIBRARY} PkgConfig::PCRE2)
# OpenMesh's headers warn on GCC 12; the one file that includes them is ours to keep clean.
set_source_files_properties(src/decimate_openmesh.cpp PROPERTIES COMPILE_OPTIONS "-Wno-deprecated-copy;-Wno-unused-variable")
