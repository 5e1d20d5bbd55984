# What a batch command needs around the meshes: the inputs it reads (folder scan, manifests,
# archives, the objaverse layout, metadata joins), the
# lock on its output folder, progress lines, failure-reason tallies and path text in JSON.
add_library(edgebench_batch
  src/list_inputs.cpp
  src/read_manifest.cpp
  src/join_metadata.cpp
  src/objaverse_folder.cpp
  src/archive_inputs.cpp
  src/csv.cpp
  src/tar_file.cpp
  src/parts.cpp
  src/list_mesh_files.cpp
  src/output_lock.cpp
  src/progress.cpp
  src/failure_reasons.cpp
)
target_include_directories(edgebench_batch PUBLIC include)
find_package(LibArchive REQUIRED)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
target_link_libraries(edgebench_batch PUBLIC edgebench_load PRIVATE nlohmann_json::nlohmann_json TBB::tbb LibArchive::LibArchive ${XXHASH_LIBRARY})
