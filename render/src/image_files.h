// Writing image files without OpenImageIO: PNG framed here, EXR through OpenEXR's core API,
// both deflated by libdeflate (decoding textures is textures.h's). Files are written under a
// temporary name and renamed, so a killed run leaves no truncated image under a final name.
//
// Cost (measured in docs/BENCHMARKS.md, 512 x 512 views): a PNG is one pass of the "up" filter
// and one deflate over 4 * w * h bytes (three allocations of that size); an EXR one predictor
// pass and one deflate per 16-row chunk over 16 (float) or 8 (half) bytes per pixel, an
// all-zero chunk only once per file. About 3 ms per PNG and 10 ms per float EXR of a typical view.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace edgebench::render {

// 8-bit RGBA, straight alpha, sRGB (an sRGB chunk says so), row-major, top row first.
void write_png_file(const std::string& path, int width, int height, const uint8_t* rgba);

// Four float channels R, G, B, A, row-major; stored as float32, or as float16 when `half`.
// No time stamp or other run-dependent attribute: the bytes are a function of the pixels. An
// all-zero pixel is stored as `background` (default zero), and a full tile of background pixels
// is compressed once per file and its bytes reused.
void write_exr_file(const std::string& path, int width, int height, const float* rgba, bool half, const float background[4] = nullptr);

}  // namespace edgebench::render
