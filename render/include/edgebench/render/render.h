// Conditioning views of one object: shaded colour, albedo, normal + depth (SPEC 6).
//
// Cost of a view: (spp + 1) samples per pixel that a triangle's projection (grown 1.5 pixels)
// reaches (the rest is background without a sample), one shading evaluation per covered
// sample, three edge tests per pixel of each face's projected box, O(width * height) memory for
// the images. A sample's face comes from rasterizing the faces' projections where every vertex
// is in front of the camera (O(V + F) per view, then per face and pixel of its box three edge
// tests and per sample three more and a depth test), else from Embree rays in packets of 16
// (the BVH is built once per object, O(F log F)).
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "edgebench/core/mesh.h"
#include "edgebench/render/camera.h"

namespace edgebench::render {

// The mesh in the render frame: centred on its bounding box, longest side 1 (so inside
// [-0.5, 0.5]^3), glTF's +Y up turned to +Z up, front +Z to -Y. Attributes are kept.
Mesh to_render_frame(Mesh mesh);

// The studio model's lights, fixed to the world (render frame: +Z up, the front faces -Y), so
// a view from behind sees the object's shadowed side. Radiometry as Cycles': a sun of
// irradiance E lights a Lambert surface of albedo a at angle theta to radiance a E cos(theta) / pi.
struct StudioLights {
  float key_direction[3] = {-0.45f, -0.62f, 0.64f};  // toward the key sun (front left, above); casts hard shadows
  float key_irradiance = 3.2f;
  float fill_direction[3] = {0.72f, 0.48f, 0.50f};    // toward the fill sun (back right); no shadows
  float fill_irradiance = 1.1f;
  float environment = 0.45f;  // uniform sky radiance, diffuse only (not seen in reflections), occluded by the object
  float exposure = 1.0f;      // linear scale before the tone curve
  float white = 2.5f;         // the tone curve's white point: linear `white` maps to 1 (docs/RENDER.md, "Studio shading")
};

enum class Shading {
  flat,    // per face: albedo x (ambient + two camera-fixed Lambert lamps); no shadows, no tone curve
  studio,  // per sample: smooth normals, metallic-roughness (Lambert + GGX), world-fixed suns with a
           // shadow, an occluded sky, a tone curve (docs/RENDER.md, "Studio shading")
};

struct RenderOptions {
  int spp = 4;           // jittered samples per pixel for colour, albedo and alpha (stratified when square)
  bool preview = false;  // wireframe overlay, back faces tinted (a report's picture, not training data)
  uint64_t seed = 0;     // jitter; images are a pure function of (mesh, camera, options)
  bool trace_only = false;  // find every sample's face with Embree rays, also where the projection is rasterized (tests compare the two)
  Shading shading = Shading::flat;
  bool file_normals = true;  // studio: interpolate the file's vertex normals where it has them (false: each face's own)
  StudioLights lights{};     // studio only
  // studio: spacing of the lattice on which shadows and occlusion are computed once per object
  // (render frame units; 1/192 is about 1.4 pixels at 512 px and the default distance 2.6, 2
  // pixels at --fill 0.8; render_batch scales it by 512 / resolution, so a lower resolution
  // pays for fewer rays). The first studio view of an ObjectScene fixes it.
  double lighting_cell = 1.0 / 192;
};

// One view's images, row-major, top row first, 4 channels per pixel.
struct ViewImages {
  int width = 0, height = 0;
  std::vector<uint8_t> color;       // sRGB, straight alpha = coverage
  std::vector<uint8_t> albedo;      // sRGB base colour, same alpha
  std::vector<float> normal_depth;  // world normal as (-X, +Z, -Y) of the render frame, planar z-depth; 0 = background
  std::vector<int> drawn;           // x0, y0, x1, y1 of each tile drawn into; every other pixel is background (zero)
};

// Time spent per phase in nanoseconds, summed over threads (so it can exceed wall time).
struct RenderTimes {
  std::atomic<int64_t> visibility_ns{0}, shade_ns{0}, encode_ns{0};  // visibility: the face under each sample
  std::atomic<int64_t> samples{0};  // samples resolved, traced or rasterized (pixels no triangle can reach have none)
};

// One object ready to render: its BVH and textures. Thread-safe: render views concurrently.
class ObjectScene {
 public:
  // `mesh` is in the render frame. Texture problems (missing file, outside the input's
  // folder, undecodable image) do not throw: the material falls back to its base colour and
  // a sentence is appended to `warnings`. Throws MeshError when Embree cannot build the scene.
  ObjectScene(Mesh mesh, std::vector<std::string>* warnings);
  ~ObjectScene();
  ObjectScene(const ObjectScene&) = delete;
  ObjectScene& operator=(const ObjectScene&) = delete;

  ViewImages render(const Camera& camera, const RenderOptions& options, RenderTimes* times = nullptr) const;
  // The same into `images`, reusing its buffers: a view of the same size costs no allocation,
  // and only its drawn tiles are cleared (fresh 512 px buffers are 6 MB to allocate and zero).
  void render(const Camera& camera, const RenderOptions& options, RenderTimes* times, ViewImages& images) const;
  const double* bbox_min() const;
  const double* bbox_max() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// "00007" for view 7: G-Objaverse's five digits (indices are never negative).
std::string view_name(int index);

// How a view's images are stored (docs/RENDER.md, "Conventions"; `--style gobjaverse` sets
// the G-Objaverse column).
struct ViewFileOptions {
  bool preview = false;              // only NNNNN_preview.png (and the JSON)
  bool exr_half = false;             // the EXR as float16 (else float32)
  bool premultiplied_alpha = false;  // colour PNG: RGB x alpha in the stored sRGB values (else straight)
  bool opaque_albedo = false;        // albedo PNG: over black with alpha 255 (else straight, alpha = coverage)
  float background_normal[3] = {0, 0, 0};  // the EXR's RGB where nothing is hit (depth stays 0)
};

// Writes `folder/NNNNN.png`, `NNNNN_albedo.png`, `NNNNN_nd.exr` and `NNNNN.json` for view
// `index` (the preview writes only `NNNNN_preview.png` and the JSON). Throws
// std::runtime_error naming the file on a write failure.
void write_view(const std::string& folder, int index, const Camera& camera, const ViewImages& images,
                const ObjectScene& scene, const ViewFileOptions& files = {});

// 8-bit RGBA PNG (straight alpha, sRGB chunk), framed here and deflated by libdeflate (image_files.h).
void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba);

// Tiles equally sized RGBA images left to right, top to bottom, `columns` per row, on white,
// each with its label (cut to the tile's width; a built-in font, capitals) in a band below.
std::vector<uint8_t> contact_sheet(const std::vector<const ViewImages*>& tiles, const std::vector<std::string>& labels, int columns,
                                   int* width, int* height);

}  // namespace edgebench::render
