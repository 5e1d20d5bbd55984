find_package(embree 3 REQUIRED)
# Debian's OpenImageIO CMake package insists on the command-line tools (openimageio-tools);
# pkg-config needs only the library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET GLOBAL OpenImageIO)

add_library(edgebench_render
  src/camera.cpp
  src/render_frame.cpp
  src/embree_scene.cpp
  src/textures.cpp
  src/render_view.cpp
  src/write_view.cpp
  src/render_batch.cpp
)
target_include_directories(edgebench_render PUBLIC include PRIVATE src)
target_link_libraries(edgebench_render PUBLIC edgebench_core
  PRIVATE embree PkgConfig::OIIO TBB::tbb nlohmann_json::nlohmann_json)
