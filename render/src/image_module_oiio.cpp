// The OpenImageIO half of image_module.h: any format OpenImageIO reads, from memory.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "image_module.h"

namespace {
namespace OIIO = OIIO_NAMESPACE;

int fail(char* error, size_t error_size, const std::string& text) {
  if (error_size > 0) {
    const size_t n = std::min(error_size - 1, text.size());
    std::memcpy(error, text.data(), n);
    error[n] = 0;
  }
  return -1;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int edgebench_image_decode(const uint8_t* bytes, size_t size, const char* format,
                                                                             uint8_t** rgba, int* width, int* height, char* error,
                                                                             size_t error_size) {
  OIIO::Filesystem::IOMemReader proxy(const_cast<uint8_t*>(bytes), size);
  OIIO::ImageSpec config;
  void* ptr = &proxy;
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &ptr);
  // Textures are straight alpha (glTF, PNG): readers that would premultiply (TGA) do not.
  config.attribute("oiio:UnassociatedAlpha", 1);
  // The extension tells OpenImageIO which reader to try first; the name is never opened.
  const std::string name = std::string("image.") + (format && *format ? format : "png");
  auto in = OIIO::ImageInput::open(name, &config);
  if (!in) return fail(error, error_size, OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int channels = spec.nchannels;
  if (spec.width < 1 || spec.height < 1 || channels < 1 || spec.width > EDGEBENCH_MAX_IMAGE_SIDE ||
      spec.height > EDGEBENCH_MAX_IMAGE_SIDE || size_t(spec.width) * size_t(spec.height) > EDGEBENCH_MAX_IMAGE_PIXELS)
    return fail(error, error_size, std::to_string(spec.width) + " x " + std::to_string(spec.height) + " pixels: larger than " +
                                       std::to_string(EDGEBENCH_MAX_IMAGE_SIDE) + " on a side or 8192 x 8192 in all");
  std::vector<uint8_t> native(size_t(spec.width) * size_t(spec.height) * size_t(channels));
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, native.data())) return fail(error, error_size, in->geterror());
  const size_t texels = size_t(spec.width) * size_t(spec.height);
  auto* out = static_cast<uint8_t*>(std::malloc(4 * texels));
  if (!out) return fail(error, error_size, "out of memory");
  for (size_t i = 0; i < texels; ++i) {
    const uint8_t* s = &native[i * size_t(channels)];
    uint8_t* d = &out[4 * i];
    if (channels >= 3) d[0] = s[0], d[1] = s[1], d[2] = s[2];
    else d[0] = d[1] = d[2] = s[0];
    d[3] = channels == 2 ? s[1] : channels >= 4 ? s[3] : 255;
  }
  *rgba = out, *width = spec.width, *height = spec.height;
  return 0;
}

extern "C" __attribute__((visibility("default"))) void edgebench_image_free(uint8_t* rgba) { std::free(rgba); }
