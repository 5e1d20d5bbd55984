// Base-colour textures of one object through OpenImageIO's TextureSystem (shared by the
// process): files by name, embedded GLB images through an in-memory IOProxy.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "edgebench/core/mesh.h"

namespace edgebench::render {

class TextureSet {
 public:
  // One texture per material (or none). Unreadable textures are dropped with a warning.
  TextureSet(const Mesh& mesh, std::vector<std::string>* warnings);
  ~TextureSet();
  TextureSet(const TextureSet&) = delete;
  TextureSet& operator=(const TextureSet&) = delete;

  bool has_texture(size_t material) const;
  // Linear RGBA at texture coordinates (u, v) of the mesh (v up, as assimp gives them),
  // bilinear, repeating. Thread-safe.
  void lookup(size_t material, float u, float v, float rgba[4]) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace edgebench::render
