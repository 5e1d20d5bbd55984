# Readers and writers: assimp and the glTF passes (check, plain conversion, meshopt), the helper
# processes that load under a memory and time budget and their wire format, OBJ/PLY/GLB writing,
# and the quantized-mesh codec.
add_library(edgebench_load
  src/load_assimp.cpp
  src/check_gltf.cpp
  src/gltf_document.cpp
  src/gltf_plain.cpp
  src/load_isolated.cpp
  src/write_mesh.cpp
  src/base64.cpp
  src/quantized_mesh_codec.cpp
)
target_include_directories(edgebench_load PUBLIC include)
find_package(Eigen3 REQUIRED NO_MODULE)
find_path(MESHOPTIMIZER_INCLUDE meshoptimizer.h REQUIRED)
find_library(MESHOPTIMIZER_LIBRARY meshoptimizer REQUIRED)
target_include_directories(edgebench_load PRIVATE ${MESHOPTIMIZER_INCLUDE})
target_link_libraries(edgebench_load PUBLIC edgebench_core
                      PRIVATE assimp::assimp nlohmann_json::nlohmann_json Eigen3::Eigen ${MESHOPTIMIZER_LIBRARY})
