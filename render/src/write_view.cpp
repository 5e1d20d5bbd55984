#include <algorithm>
#include <fstream>
#include <stdexcept>

#include "edgebench/render/render.h"
#include "image_files.h"
#include "label_text.h"

namespace edgebench::render {
std::string view_name(int index) {
  const std::string digits = std::to_string(index);
  return std::string(digits.size() < 5 ? 5 - digits.size() : 0, '0') + digits;
}

void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba) {
  if (rgba.size() != size_t(width) * size_t(height) * 4) throw std::invalid_argument(path + ": pixel count does not match the size");
  write_png_file(path, width, height, rgba.data());
}

// RGB x alpha of straight-alpha 8-bit RGBA (in the stored values: over black as an image
// viewer composites); with `opaque`, alpha becomes 255. Only the drawn tiles hold anything but
// zeros, so only they are visited; outside them a pixel is (0, 0, 0, 0), or (0, 0, 0, 255) when opaque.
static std::vector<uint8_t> over_black(const ViewImages& images, const std::vector<uint8_t>& rgba, bool opaque) {
  std::vector<uint8_t> out;
  if (opaque) {
    out.resize(rgba.size());
    for (size_t i = 3; i < out.size(); i += 4) out[i] = 255;
  } else {
    out.assign(rgba.size(), 0);
  }
  const size_t width = size_t(images.width);
  for (size_t t = 0; t + 3 < images.drawn.size(); t += 4)
    for (int y = images.drawn[t + 1]; y < images.drawn[t + 3]; ++y)
      for (size_t p = size_t(y) * width + size_t(images.drawn[t]); p < size_t(y) * width + size_t(images.drawn[t + 2]); ++p) {
        const unsigned a = rgba[4 * p + 3];
        for (size_t k = 0; k < 3; ++k) out[4 * p + k] = uint8_t((rgba[4 * p + k] * a + 127) / 255);
        out[4 * p + 3] = opaque ? 255 : uint8_t(a);
      }
  return out;
}

void write_view(const std::string& folder, int index, const Camera& camera, const ViewImages& images,
                const ObjectScene& scene, const ViewFileOptions& files) {
  const std::string base = folder + "/" + view_name(index);
  if (files.preview) {
    write_png(base + "_preview.png", images.width, images.height, images.color);
  } else {
    write_png(base + ".png", images.width, images.height, files.premultiplied_alpha ? over_black(images, images.color, false) : images.color);
    write_png(base + "_albedo.png", images.width, images.height, files.opaque_albedo ? over_black(images, images.albedo, true) : images.albedo);
    // A pixel nothing covers is all zero (render writes depth with every covered pixel's normal).
    const float* n = files.background_normal;
    const float background[4] = {n[0], n[1], n[2], 0};
    write_exr_file(base + "_nd.exr", images.width, images.height, images.normal_depth.data(), files.exr_half, background);
  }
  std::ofstream json(base + ".json");
  json << camera_to_json(camera, scene.bbox_min(), scene.bbox_max());
  if (!json.flush()) throw std::runtime_error(base + ".json: cannot write");
}

std::vector<uint8_t> contact_sheet(const std::vector<const ViewImages*>& tiles, const std::vector<std::string>& labels, int columns,
                                   int* width, int* height) {
  if (tiles.empty() || columns < 1) throw std::invalid_argument("contact sheet: no images");
  if (labels.size() != tiles.size()) throw std::invalid_argument("contact sheet: one label per image");
  const int tw = tiles[0]->width, th = tiles[0]->height;
  const int scale = std::max(1, tw / 128), band = (kGlyphHeight + 3) * scale;  // label band under each tile
  const int rows = int((tiles.size() + columns - 1) / columns);
  *width = tw * columns, *height = (th + band) * rows;
  std::vector<uint8_t> sheet(size_t(*width) * *height * 4, 255);
  static const uint8_t kInk[3] = {0, 0, 0};
  for (size_t i = 0; i < tiles.size(); ++i) {
    if (tiles[i]->width != tw || tiles[i]->height != th) throw std::invalid_argument("contact sheet: images differ in size");
    const int ox = int(i % columns) * tw, oy = int(i / columns) * (th + band);
    for (int y = 0; y < th; ++y)
      for (int x = 0; x < tw; ++x) {
        const uint8_t* s = &tiles[i]->color[4 * (size_t(y) * tw + x)];
        uint8_t* d = &sheet[4 * (size_t(oy + y) * *width + ox + x)];
        // Over white, in sRGB space: a picture, not data.
        for (int c = 0; c < 3; ++c) d[c] = uint8_t((s[c] * s[3] + 255 * (255 - s[3]) + 127) / 255);
        d[3] = 255;
      }
    const std::string text = fit_text(labels[i], (tw - 2 * scale) / (kGlyphAdvance * scale));
    draw_text(sheet.data(), *width, *height, ox + scale, oy + th + scale, text, scale, kInk);
  }
  return sheet;
}

}  // namespace edgebench::render
