// Base-colour textures of one object, decoded once to 8-bit RGBA and sampled bilinearly by
// our own lookup (no mip-maps, as Cycles' default "Linear" interpolation).
//
// Decoding: PNG through libspng and JPEG through libjpeg-turbo in this process; every other
// format (BMP, TGA, DDS, SGI, TIFF, WebP, ...) and any PNG/JPEG those refuse through
// OpenImageIO in a module loaded on first need (image_module.h), so a run without such
// textures never pays for OpenImageIO's ~260 shared libraries at start-up.
//
// Cost: decoding is O(texels) once per object; a lookup is four texel reads and one table
// look-up per channel, no allocation.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "edgebench/core/mesh.h"

namespace edgebench::render {

struct DecodedImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // row-major, top row first; grey expanded, missing alpha 255
};

// Decodes a PNG held in memory to 8-bit RGBA with libspng (palette, grey, 16-bit and tRNS
// expanded; no gamma applied). Returns false and sets `error` when the bytes are not a readable
// PNG (a bad CRC included).
bool decode_png(const uint8_t* bytes, size_t size, std::vector<uint8_t>& rgba, int& width, int& height, std::string& error,
                size_t max_pixels = SIZE_MAX);

// Decodes an encoded image; `format` is the file extension (a hint for the module). Returns
// false and sets `error` when no decoder can read it, or when it has more than `max_pixels`
// (and EDGEBENCH_MAX_IMAGE_PIXELS) pixels: refused from the header, before decoding.
bool decode_image(const uint8_t* bytes, size_t size, const std::string& format, DecodedImage& out, std::string& error,
                  size_t max_pixels = SIZE_MAX);

// Pixels all textures of one object may decode to together (512 MiB of RGBA): N hostile
// textures cannot take N GiB of a shared node. A texture beyond it is dropped with a warning.
constexpr size_t kTexturePixelsPerObject = size_t(2) * 8192 * 8192;

class TextureSet {
 public:
  // One texture per material (or none). Unreadable textures are dropped with a warning.
  TextureSet(const Mesh& mesh, std::vector<std::string>* warnings);
  ~TextureSet();
  TextureSet(const TextureSet&) = delete;
  TextureSet& operator=(const TextureSet&) = delete;

  bool has_texture(size_t material) const { return material < per_material_.size() && per_material_[material] >= 0; }
  // Linear RGBA at texture coordinates (u, v) of the mesh (v up, as assimp gives them),
  // bilinear between texel centres, repeating; interpolated in sRGB, then linearized (as
  // Cycles does for 8-bit images). Thread-safe.
  void lookup(size_t material, float u, float v, float rgba[4]) const;

 private:
  std::vector<DecodedImage> images_;
  std::vector<int> per_material_;  // index into images_, -1: no texture
};

}  // namespace edgebench::render
