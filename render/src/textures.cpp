#include "textures.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/texture.h>

#include <atomic>
#include <cmath>

namespace edgebench::render {
namespace {
namespace OIIO = OIIO_NAMESPACE;

OIIO::TextureSystem* shared_texture_system() {
  static OIIO::TextureSystem* ts = [] {
    OIIO::TextureSystem* t = OIIO::TextureSystem::create(true);
    t->attribute("max_memory_MB", 512.0f);
    return t;
  }();
  return ts;
}

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

}  // namespace

struct TextureSet::Impl {
  struct Entry {
    OIIO::ustring name;
    OIIO::TextureSystem::TextureHandle* handle = nullptr;
    int channels = 0;
  };
  std::vector<Entry> per_material;                              // empty name: no texture
  std::vector<std::unique_ptr<OIIO::Filesystem::IOMemReader>> proxies;  // embedded images, alive while cached
  std::vector<OIIO::ustring> registered;                        // names to invalidate at the end
};

TextureSet::TextureSet(const Mesh& mesh, std::vector<std::string>* warnings) : impl_(std::make_unique<Impl>()) {
  static std::atomic<uint64_t> object_counter{0};
  const uint64_t object = object_counter++;
  OIIO::TextureSystem* ts = shared_texture_system();
  std::vector<OIIO::ustring> image_names;
  for (size_t i = 0; i < mesh.images.size(); ++i) {
    // The extension tells OpenImageIO which reader to use; the name is never opened as a file.
    const std::string ext = mesh.images[i].format.empty() ? "png" : mesh.images[i].format;
    const OIIO::ustring name("edgebench-embedded/" + std::to_string(object) + "/" + std::to_string(i) + "." + ext);
    auto proxy = std::make_unique<OIIO::Filesystem::IOMemReader>(mesh.images[i].bytes.data(), mesh.images[i].bytes.size());
    OIIO::ImageSpec config;
    void* ptr = proxy.get();
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &ptr);
    ts->imagecache()->add_file(name, nullptr, &config, true);
    impl_->proxies.push_back(std::move(proxy));
    impl_->registered.push_back(name);
    image_names.push_back(name);
  }
  impl_->per_material.resize(mesh.materials.size());
  for (size_t m = 0; m < mesh.materials.size(); ++m) {
    const Material& material = mesh.materials[m];
    if (material.base_color_texture.empty()) continue;
    OIIO::ustring name;
    if (material.texture_image >= 0 && size_t(material.texture_image) < image_names.size()) {
      name = image_names[material.texture_image];
    } else if (!material.texture_file.empty()) {
      name = OIIO::ustring(material.texture_file);
      impl_->registered.push_back(name);
    } else {
      if (warnings) warnings->push_back("texture '" + material.base_color_texture + "' is missing or outside the input's folder; base colour used");
      continue;
    }
    Impl::Entry e;
    e.name = name;
    e.handle = ts->get_texture_handle(name);
    if (!e.handle || !ts->get_texture_info(e.handle, nullptr, 0, OIIO::ustring("channels"), OIIO::TypeInt, &e.channels) || e.channels < 1) {
      const std::string error = ts->geterror();
      if (warnings) warnings->push_back("texture '" + material.base_color_texture + "' cannot be read (" + (error.empty() ? "unknown error" : error) + "); base colour used");
      continue;
    }
    impl_->per_material[m] = e;
  }
}

TextureSet::~TextureSet() {
  OIIO::TextureSystem* ts = shared_texture_system();
  for (const OIIO::ustring& name : impl_->registered) ts->invalidate(name, true);
}

bool TextureSet::has_texture(size_t material) const {
  return material < impl_->per_material.size() && impl_->per_material[material].handle;
}

void TextureSet::lookup(size_t material, float u, float v, float rgba[4]) const {
  const Impl::Entry& e = impl_->per_material[material];
  OIIO::TextureOpt opt;
  opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
  opt.interpmode = OIIO::TextureOpt::InterpBilinear;
  opt.mipmode = OIIO::TextureOpt::MipModeNoMIP;
  opt.fill = 1.0f;  // a missing alpha channel reads as opaque
  float texel[4] = {1, 1, 1, 1};
  // OpenImageIO's t runs down the image; assimp's v runs up.
  if (!shared_texture_system()->texture(e.handle, nullptr, opt, u, 1.0f - v, 0, 0, 0, 0, 4, texel)) {
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 1;
    return;
  }
  const float alpha = e.channels == 2 ? texel[1] : e.channels >= 4 ? texel[3] : 1.0f;
  if (e.channels < 3) texel[1] = texel[2] = texel[0];
  for (int c = 0; c < 3; ++c) rgba[c] = srgb_to_linear(texel[c]);
  rgba[3] = alpha;
}

}  // namespace edgebench::render
