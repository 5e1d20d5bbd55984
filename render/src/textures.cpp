#include "textures.h"

#include <dlfcn.h>
#include <spng.h>
#include <webp/decode.h>
#include <turbojpeg.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "edgebench/core/text_file.h"
#include "image_module.h"

namespace edgebench::render {
namespace {

// Why a w x h image is not decoded under a budget of `max_pixels`; decode_image tells this
// refusal (final: no other decoder is tried) by kOverBudget.
constexpr const char* kOverBudget = " left of the texture budget";
std::string pixels_refused(uint64_t w, uint64_t h, size_t max_pixels) {
  return std::to_string(w) + " x " + std::to_string(h) + " pixels, more than the " + std::to_string(max_pixels) + kOverBudget +
         " (8192 x 8192 per texture, twice that per object)";
}

struct SpngContext {
  spng_ctx* ctx;
  explicit SpngContext(int flags) : ctx(spng_ctx_new(flags)) {
    if (!ctx) throw std::bad_alloc();
  }
  ~SpngContext() { spng_ctx_free(ctx); }
};

}  // namespace

bool decode_png(const uint8_t* bytes, size_t size, std::vector<uint8_t>& rgba, int& width, int& height, std::string& error,
                size_t max_pixels) {
  SpngContext s(0);
  spng_set_image_limits(s.ctx, EDGEBENCH_MAX_IMAGE_SIDE, EDGEBENCH_MAX_IMAGE_SIDE);
  spng_set_chunk_limits(s.ctx, 1u << 26, 1u << 28);
  spng_ihdr ihdr{};
  size_t out_size = 0;
  int e = spng_set_png_buffer(s.ctx, bytes, size);
  if (!e) e = spng_get_ihdr(s.ctx, &ihdr);
  if (!e) e = spng_decoded_image_size(s.ctx, SPNG_FMT_RGBA8, &out_size);
  if (!e && size_t(ihdr.width) * ihdr.height > max_pixels) return error = pixels_refused(ihdr.width, ihdr.height, max_pixels), false;
  if (!e) {
    rgba.resize(out_size);
    e = spng_decode_image(s.ctx, rgba.data(), out_size, SPNG_FMT_RGBA8, SPNG_DECODE_TRNS);
  }
  if (e) {
    error = spng_strerror(e);
    return false;
  }
  width = int(ihdr.width), height = int(ihdr.height);
  return true;
}

namespace {

bool decode_jpeg(const uint8_t* bytes, size_t size, DecodedImage& out, std::string& error, size_t max_pixels) {
  tjhandle tj = tjInitDecompress();
  if (!tj) return error = "cannot start libjpeg-turbo", false;
  int w = 0, h = 0, subsampling = 0, colorspace = 0;
  bool ok = tjDecompressHeader3(tj, bytes, static_cast<unsigned long>(size), &w, &h, &subsampling, &colorspace) == 0 && w > 0 && h > 0 &&
            w <= EDGEBENCH_MAX_IMAGE_SIDE && h <= EDGEBENCH_MAX_IMAGE_SIDE;
  if (ok && size_t(w) * size_t(h) > max_pixels) {
    tjDestroy(tj);
    return error = pixels_refused(uint64_t(w), uint64_t(h), max_pixels), false;
  }
  if (ok) {
    out.rgba.resize(size_t(w) * size_t(h) * 4);
    // Default flags: accurate integer DCT and smooth chroma upsampling, libjpeg's own defaults
    // (what OpenImageIO and Blender decode with).
    ok = tjDecompress2(tj, bytes, static_cast<unsigned long>(size), out.rgba.data(), w, 0, h, TJPF_RGBA, 0) == 0;
  }
  if (!ok) error = tjGetErrorStr2(tj);
  tjDestroy(tj);
  out.width = w, out.height = h;
  return ok;
}

// libwebp directly: OpenImageIO's WebP reader premultiplies alpha, and textures are straight.
bool decode_webp(const uint8_t* bytes, size_t size, DecodedImage& out, std::string& error, size_t max_pixels) {
  int w = 0, h = 0;
  if (!WebPGetInfo(bytes, size, &w, &h) || w < 1 || h < 1 || w > EDGEBENCH_MAX_IMAGE_SIDE || h > EDGEBENCH_MAX_IMAGE_SIDE)
    return error = "not a WebP image of at most " + std::to_string(EDGEBENCH_MAX_IMAGE_SIDE) + " pixels on a side", false;
  if (size_t(w) * size_t(h) > max_pixels) return error = pixels_refused(uint64_t(w), uint64_t(h), max_pixels), false;
  out.rgba.resize(size_t(w) * size_t(h) * 4);
  if (!WebPDecodeRGBAInto(bytes, size, out.rgba.data(), out.rgba.size(), w * 4)) return error = "WebP data does not decode", false;
  out.width = w, out.height = h;
  return true;
}

bool decode_with_module(const uint8_t* bytes, size_t size, const std::string& format, DecodedImage& out, std::string& error,
                        size_t max_pixels) {
  const char* why = nullptr;
  const ImageModule* m = image_module(&why);
  if (!m) return error = why, false;
  uint8_t* rgba = nullptr;
  char text[512] = {0};
  if (m->decode(bytes, size, format.c_str(), &rgba, &out.width, &out.height, text, sizeof text) != 0) return error = text, false;
  // The module refuses more than EDGEBENCH_MAX_IMAGE_PIXELS from the header; the object's
  // budget is known here only after decoding (at most one such image over it at a time).
  if (size_t(out.width) * size_t(out.height) > max_pixels) {
    m->release(rgba);
    return error = pixels_refused(uint64_t(out.width), uint64_t(out.height), max_pixels), false;
  }
  out.rgba.assign(rgba, rgba + size_t(out.width) * size_t(out.height) * 4);
  m->release(rgba);
  return true;
}

// sRGB-encoded value to linear: a table in 1/4096 steps (one more entry, for 1.0), interpolated
// (error below 2e-6). Built at start-up, so a lookup pays no initialization guard.
std::vector<float> make_srgb_table() {
  std::vector<float> t(4098);
  for (size_t i = 0; i < t.size(); ++i) {
    const double s = std::min(1.0, double(i) / 4096);
    t[i] = float(s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4));
  }
  return t;
}
const std::vector<float> kSrgbToLinear = make_srgb_table();

// A texel's four channels as one value (GCC/Clang vector extensions; SSE2 on x86-64).
using Texel = float __attribute__((vector_size(16)));
using TexelBytes = uint8_t __attribute__((vector_size(4)));
using TexelInts = int32_t __attribute__((vector_size(16)));
Texel load_texel(const uint8_t* p) {
  TexelBytes b;
  std::memcpy(&b, p, 4);
  return __builtin_convertvector(__builtin_convertvector(b, TexelInts), Texel);  // via int32: one cvtdq2ps
}

// Texel index i mod n, and the weight of texel i + 1, for a coordinate |x| < 1e7 in texel units.
size_t wrap(float x, int n, float& weight) {
  int64_t k = int64_t(x);  // std::floor is a libm call without SSE4.1
  k -= x < float(k) ? 1 : 0;
  weight = x - float(k);
  if (k >= 0 && k < n) return size_t(k);
  const int64_t r = k % n;
  return size_t(r < 0 ? r + n : r);
}

}  // namespace

const ImageModule* image_module(const char** error) {
  static ImageModule module;
  static std::string failure;
  static std::once_flag once;
  std::call_once(once, [] {
    std::string path;
    if (const char* env = std::getenv("EDGEBENCH_IMAGE_MODULE"); env && *env) {
      path = env;
    } else {
      std::error_code ec;
      path = (std::filesystem::read_symlink("/proc/self/exe", ec).parent_path() / "libedgebench_image_oiio.so").string();
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* e = dlerror();
      failure = "the image module for formats other than PNG and JPEG cannot be loaded (" + std::string(e ? e : path) +
                "; set EDGEBENCH_IMAGE_MODULE to libedgebench_image_oiio.so)";
      return;
    }
    module.decode = reinterpret_cast<edgebench_image_decode_fn>(dlsym(handle, "edgebench_image_decode"));
    module.release = reinterpret_cast<edgebench_image_free_fn>(dlsym(handle, "edgebench_image_free"));
    if (!module.decode || !module.release) failure = path + " is not an edgebench image module";
  });
  if (!failure.empty()) {
    if (error) *error = failure.c_str();
    return nullptr;
  }
  return &module;
}

bool decode_image(const uint8_t* bytes, size_t size, const std::string& format, DecodedImage& out, std::string& error,
                  size_t max_pixels) {
  max_pixels = std::min(max_pixels, EDGEBENCH_MAX_IMAGE_PIXELS);
  static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const uint8_t kJpeg[3] = {0xFF, 0xD8, 0xFF};
  std::string fast_error;
  // The file's own signature decides, not its name; the module gets whatever the fast paths
  // refuse (CMYK JPEG, say), so it has the last word.
  if (size >= 8 && std::memcmp(bytes, kPng, 8) == 0 && decode_png(bytes, size, out.rgba, out.width, out.height, fast_error, max_pixels))
    return true;
  if (size >= 3 && std::memcmp(bytes, kJpeg, 3) == 0 && decode_jpeg(bytes, size, out, fast_error, max_pixels)) return true;
  if (size >= 12 && std::memcmp(bytes, "RIFF", 4) == 0 && std::memcmp(bytes + 8, "WEBP", 4) == 0)
    return decode_webp(bytes, size, out, error, max_pixels);  // EXT_texture_webp
  if (fast_error.find(kOverBudget) != std::string::npos) return error = fast_error, false;  // not the module's to retry
  if (decode_with_module(bytes, size, format, out, error, max_pixels)) return true;
  if (!fast_error.empty()) error = fast_error + "; " + error;
  return false;
}

TextureSet::TextureSet(const Mesh& mesh, std::vector<std::string>* warnings) {
  auto warn = [&](const std::string& text) {
    if (warnings) warnings->push_back(text);
  };
  std::vector<int> embedded(mesh.images.size(), -2);  // decoded index, -2: not yet tried, -1: unreadable
  std::vector<std::pair<std::string, int>> files;    // texture file -> decoded index (-1: unreadable)
  size_t budget = kTexturePixelsPerObject;
  auto decode = [&](const uint8_t* bytes, size_t size, const std::string& format, const std::string& name) {
    DecodedImage image;
    std::string error;
    if (!decode_image(bytes, size, format, image, error, budget)) {
      warn("texture '" + name + "' cannot be read (" + (error.empty() ? "unknown error" : error) + "); base colour used");
      return -1;
    }
    budget -= size_t(image.width) * size_t(image.height);
    images_.push_back(std::move(image));
    return int(images_.size()) - 1;
  };
  per_material_.assign(mesh.materials.size(), -1);
  for (size_t m = 0; m < mesh.materials.size(); ++m) {
    const Material& material = mesh.materials[m];
    if (material.base_color_texture.empty()) continue;
    if (material.texture_image >= 0 && size_t(material.texture_image) < mesh.images.size()) {
      int& index = embedded[size_t(material.texture_image)];
      const EncodedImage& e = mesh.images[size_t(material.texture_image)];
      if (index == -2) index = decode(e.bytes.data(), e.bytes.size(), e.format, material.base_color_texture);
      per_material_[m] = index;
    } else if (!material.texture_file.empty()) {
      auto it = std::find_if(files.begin(), files.end(), [&](const auto& f) { return f.first == material.texture_file; });
      if (it == files.end()) {
        std::string bytes;
        try {
          bytes = read_whole_file(material.texture_file);
        } catch (const std::exception& e) {
          warn("texture '" + material.base_color_texture + "' cannot be read (" + e.what() + "); base colour used");
          files.emplace_back(material.texture_file, -1);
          continue;
        }
        const std::string ext = std::filesystem::path(material.texture_file).extension().string();
        const int index = decode(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), ext.empty() ? "" : ext.substr(1),
                                 material.base_color_texture);
        it = files.emplace(files.end(), material.texture_file, index);
      }
      per_material_[m] = it->second;
    } else {
      warn("texture '" + material.base_color_texture + "' is missing or outside the input's folder; base colour used");
    }
  }
}

TextureSet::~TextureSet() = default;

void TextureSet::lookup(size_t material, float u, float v, float rgba[4]) const {
  const DecodedImage& img = images_[size_t(per_material_[material])];
  // Texel centres at (i + 0.5) / width; the image's rows run down, assimp's v runs up.
  float x = u * float(img.width) - 0.5f, y = (1.0f - v) * float(img.height) - 0.5f;
  if (!(std::abs(x) < 1e7f)) x = 0;  // NaN or far outside: any texel is as right as another
  if (!(std::abs(y) < 1e7f)) y = 0;
  float ax, ay;
  const size_t x0 = wrap(x, img.width, ax), x1 = x0 + 1 == size_t(img.width) ? 0 : x0 + 1;
  const size_t y0 = wrap(y, img.height, ay), y1 = y0 + 1 == size_t(img.height) ? 0 : y0 + 1;
  const uint8_t* row0 = &img.rgba[4 * y0 * size_t(img.width)];
  const uint8_t* row1 = &img.rgba[4 * y1 * size_t(img.width)];
  const Texel t00 = load_texel(row0 + 4 * x0), t01 = load_texel(row0 + 4 * x1);
  const Texel t10 = load_texel(row1 + 4 * x0), t11 = load_texel(row1 + 4 * x1);
  const Texel top = t00 + ax * (t01 - t00), bottom = t10 + ax * (t11 - t10);
  const Texel texel = (top + ay * (bottom - top)) * (1.0f / 255.0f);
  // sRGB to linear on all lanes at once: the table index and the fraction as vectors.
  const Texel scaled = texel * 4096.0f;
  const TexelInts i = __builtin_convertvector(scaled, TexelInts);
  const Texel fraction = scaled - __builtin_convertvector(i, Texel);
  const float* table = kSrgbToLinear.data();
  for (int c = 0; c < 3; ++c) rgba[c] = table[i[c]] + fraction[c] * (table[i[c] + 1] - table[i[c]]);
  rgba[3] = texel[3];
}

}  // namespace edgebench::render
