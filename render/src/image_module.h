// The boundary to the OpenImageIO decoding module (libedgebench_image_oiio.so, built from
// image_module_oiio.cpp). It is loaded with dlopen the first time an image needs it, from
// $EDGEBENCH_IMAGE_MODULE or beside the running executable.
#pragma once
#include <cstddef>
#include <cstdint>

// Larger images are refused by every decoder, from their header, before any pixel is allocated
// (three 819 KB PNGs of 16384^2 took 3.16 GB and 139 s for one 32-px view): at most 16384 on a
// side and 8192^2 pixels (256 MiB of RGBA; Objaverse's largest textures are 8192^2).
#define EDGEBENCH_MAX_IMAGE_SIDE 16384
#define EDGEBENCH_MAX_IMAGE_PIXELS (size_t(8192) * 8192)

extern "C" {
// Decodes `size` bytes (format: the file extension, a hint) to 8-bit RGBA in a buffer the
// module allocates (release it with edgebench_image_free). Returns 0, or -1 with a sentence in
// `error`.
typedef int (*edgebench_image_decode_fn)(const uint8_t* bytes, size_t size, const char* format, uint8_t** rgba, int* width,
                                         int* height, char* error, size_t error_size);
typedef void (*edgebench_image_free_fn)(uint8_t* rgba);
}

namespace edgebench::render {

struct ImageModule {
  edgebench_image_decode_fn decode = nullptr;
  edgebench_image_free_fn release = nullptr;
};

// The module, loaded once per process; nullptr (and `error` says why) when it cannot be found.
const ImageModule* image_module(const char** error);

}  // namespace edgebench::render
