// `edgebench render --export-images`: a finished render's colour views as one flat folder of
// opaque images, the input torch-fidelity and clean-fid take for FID / KID (batch.h).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "edgebench/core/text_file.h"
#include "edgebench/render/batch.h"
#include "image_files.h"
#include "textures.h"

namespace edgebench::render {
namespace fs = std::filesystem;

namespace {

bool is_view_png(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.size() == 9 && name.compare(5, 4, ".png") == 0 && std::all_of(name.begin(), name.begin() + 5, ::isdigit);
}

// The colour views of one object folder, sorted by name: NNNNN.png (edgebench layout) or
// campos_*/NNNNN/NNNNN.png (gobjaverse layout).
std::vector<fs::path> view_images(const fs::path& folder) {
  std::vector<fs::path> views;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file() && is_view_png(it->path())) views.push_back(it->path());
  std::sort(views.begin(), views.end());
  return views;
}

}  // namespace

ImageExportSummary export_view_images(const std::string& render_out, const std::string& out, const uint8_t background[3]) {
  const fs::path from(render_out), to(out);
  if (!fs::is_regular_file(from / "index.json")) throw std::runtime_error(render_out + ": no index.json (not a finished render output)");
  const nlohmann::json index = nlohmann::json::parse(read_whole_file((from / "index.json").string()), nullptr, false);
  if (index.is_discarded() || !index.contains("objects")) throw std::runtime_error(render_out + "/index.json: not a render index");
  if (index["options"].value("tar", false))
    throw std::runtime_error(render_out + ": written with --tar; unpack the tars or render without --tar to export images");
  if (index["options"].value("preview", false)) throw std::runtime_error(render_out + ": a --preview render holds no colour views");
  const bool premultiplied = index["options"].value("alpha", std::string("straight")) == "premultiplied";
  std::error_code ec;
  if (fs::exists(to, ec) && !fs::is_empty(to, ec)) throw std::runtime_error(out + ": not empty (the export writes a new folder)");
  fs::create_directories(to);
  ImageExportSummary s;
  for (const auto& entry : index["objects"]) {
    const std::string folder = entry["folder"].get<std::string>();
    // gobjaverse names are GROUP/INDEX: '/' becomes '+', which no object folder name holds
    std::string prefix = folder;
    std::replace(prefix.begin(), prefix.end(), '/', '+');
    ++s.objects;
    for (const fs::path& view : view_images(from / folder)) {
      const std::string bytes = read_whole_file(view.string());
      std::vector<uint8_t> rgba;
      int w = 0, h = 0;
      std::string error;
      if (!decode_png(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), rgba, w, h, error)) {
        s.failures.push_back(view.string() + ": " + error);
        continue;
      }
      // over the background in the stored sRGB values (what an image viewer shows); a
      // premultiplied view's RGB is already colour x alpha
      for (size_t p = 0; p < size_t(w) * size_t(h); ++p) {
        const double a = rgba[4 * p + 3] / 255.0, own = premultiplied ? 1.0 : a;
        for (int k = 0; k < 3; ++k) rgba[4 * p + k] = uint8_t(std::lround(rgba[4 * p + k] * own + background[k] * (1 - a)));
        rgba[4 * p + 3] = 255;
      }
      write_png_file((to / (prefix + "_" + view.stem().string() + ".png")).string(), w, h, rgba.data());
      ++s.images;
    }
  }
  return s;
}

}  // namespace edgebench::render
