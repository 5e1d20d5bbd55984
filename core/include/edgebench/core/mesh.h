// Mesh types shared by every edgebench library: flat arrays, no hidden structure.
#pragma once
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace edgebench {

// Material data kept from the source file for later rendering.
struct Material {
  float base_color[4] = {0.8f, 0.8f, 0.8f, 1.0f};  // linear RGBA (glTF baseColorFactor, diffuse)
  std::string base_color_texture;  // as the file names it: a relative path, "*N" (embedded), or empty
  std::string texture_file;        // that texture as a readable file inside the input's folder, or empty
  int texture_image = -1;          // that texture as an index into Mesh::images (GLB), or -1
  // glTF's metallicFactor and roughnessFactor (their texture is not read); other formats have
  // none and keep Blender's Principled BSDF defaults, a dielectric of roughness 0.5.
  float metallic = 0.0f, roughness = 0.5f;
};

// An image embedded in the source file (GLB buffer views), still encoded.
struct EncodedImage {
  std::string format;          // file extension without the dot: "png", "jpg", ...
  std::vector<uint8_t> bytes;
};

// Triangle mesh with float positions. Attribute arrays are either empty or sized per vertex.
struct Mesh {
  std::vector<float> positions;      // 3 per vertex
  std::vector<uint32_t> faces;       // 3 per triangle, in the file's winding (the front is where they run counter-clockwise)
  std::vector<float> normals;        // 3 per vertex, or empty
  std::vector<float> uvs;            // 2 per vertex, or empty
  std::vector<float> colors;         // 4 per vertex (RGBA), or empty
  std::vector<uint32_t> face_material;  // 1 per triangle, or empty
  std::vector<Material> materials;
  std::vector<EncodedImage> images;
  std::vector<std::string> notes;     // what the loader converted or ignored (e.g. a glTF extension)

  size_t vertex_count() const { return positions.size() / 3; }
  size_t face_count() const { return faces.size() / 3; }
};

// Mesh on the integer grid: coordinates are quantization bins 0..bins-1.
struct QuantizedMesh {
  std::vector<uint16_t> coords;  // 3 per vertex (x, y, z)
  std::vector<uint32_t> faces;   // 3 per triangle
  int bins = 512;

  size_t vertex_count() const { return coords.size() / 3; }
  size_t face_count() const { return faces.size() / 3; }
};

// Face-count bucket of SPEC 8: 0: F <= 1000, 1: F <= 2000, 2: F <= 4000, 3: above.
inline int face_count_bucket(size_t faces) { return faces <= 1000 ? 0 : faces <= 2000 ? 1 : faces <= 4000 ? 2 : 3; }
// The face counts of a bucket, [min, max] (bucket 3: max = SIZE_MAX), e.g. to bound sampling
// with the paper's face-count condition. Buckets outside 0..3 give {1, 0}: an empty range.
struct FaceCountRange {
  size_t min, max;
};
inline FaceCountRange face_count_bucket_range(int bucket) {
  constexpr size_t kUpper[] = {1000, 2000, 4000, SIZE_MAX};
  if (bucket < 0 || bucket > 3) return {1, 0};
  return {bucket == 0 ? 1 : kUpper[bucket - 1] + 1, kUpper[bucket]};
}

// Error about one input (a file, a mesh): the message names what and why.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace edgebench
