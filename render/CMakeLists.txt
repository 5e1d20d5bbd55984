find_package(embree 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)
# Debian's OpenImageIO CMake package insists on the command-line tools (openimageio-tools);
# pkg-config needs only the library.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET GLOBAL OpenImageIO)

add_library(edgebench_render
  src/camera.cpp
  src/render_frame.cpp
  src/embree_scene.cpp
  src/image_files.cpp
  src/export_images.cpp
  src/textures.cpp
  src/raster_visibility.cpp
  src/render_view.cpp
  src/studio_lighting.cpp
  src/microfacet.cpp
  src/sample_visibility.cpp
  src/label_text.cpp
  src/write_view.cpp
  src/render_batch.cpp
  src/render_merge.cpp
)
target_include_directories(edgebench_render PUBLIC include PRIVATE src)
target_link_libraries(edgebench_render PUBLIC edgebench_batch
  PRIVATE embree PkgConfig::SPNG PkgConfig::TURBOJPEG PkgConfig::OPENEXR PkgConfig::DEFLATE PkgConfig::WEBP TBB::tbb nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

# OpenImageIO pulls in some 260 shared libraries (0.45 s of dynamic linking per process): it
# lives in a module that textures.cpp loads only when an image is neither PNG nor JPEG.
add_library(edgebench_image_oiio MODULE src/image_module_oiio.cpp)
target_include_directories(edgebench_image_oiio PRIVATE src)
target_link_libraries(edgebench_image_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(edgebench_image_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  CXX_VISIBILITY_PRESET hidden)
add_dependencies(edgebench_render edgebench_image_oiio)

# The rasterizer's variants (AVX-512, AVX2, baseline) must round alike: no fused multiply-add.
set_source_files_properties(src/raster_visibility.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
