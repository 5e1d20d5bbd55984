add_library(edgebench_core
  src/load_assimp.cpp
  src/write_mesh.cpp
  src/clean_mesh.cpp
  src/quantize_mesh.cpp
  src/npy.cpp
  src/sample_surface.cpp
  src/list_inputs.cpp
  src/list_mesh_files.cpp
  src/progress.cpp
  src/load_isolated.cpp
  src/text_file.cpp
  src/output_lock.cpp
  src/failure_reasons.cpp
  src/check_gltf.cpp
  src/gltf_document.cpp
  src/gltf_plain.cpp
  src/topology.cpp
  src/similarity.cpp
  src/orient_cgal.cpp
  src/outside_visibility.cpp
  src/embree_triangles.cpp
  src/base64.cpp
  src/quantized_mesh_codec.cpp
  src/surface_hausdorff.cpp
)
target_include_directories(edgebench_core PUBLIC include)
find_package(CGAL REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_path(MESHOPTIMIZER_INCLUDE meshoptimizer.h REQUIRED)
find_library(MESHOPTIMIZER_LIBRARY meshoptimizer REQUIRED)
target_include_directories(edgebench_core PRIVATE ${MESHOPTIMIZER_INCLUDE})
target_link_libraries(edgebench_core PRIVATE assimp::assimp nlohmann_json::nlohmann_json TBB::tbb CGAL::CGAL Eigen3::Eigen embree
                      ${MESHOPTIMIZER_LIBRARY})
