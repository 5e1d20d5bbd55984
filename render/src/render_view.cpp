// One view: tiles of 16 x 16 pixels in parallel, each resolved first (the face under each of
// its samples: sample_visibility.h) and shaded second (lights, materials, the preview's tint
// and edges), so the two phases can be timed apart; then the samples resolve into pixels.
// Two shading models: flat (camera-fixed lamps, one light value per face and view) and studio
// (world-fixed lights, shadows and sky occlusion from studio_lighting.h, metallic-roughness,
// a tone curve; docs/RENDER.md, "Studio shading").
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "edgebench/core/face_normals.h"
#include "edgebench/core/random.h"
#include "edgebench/render/render.h"
#include "embree_scene.h"
#include "microfacet.h"
#include "sample_visibility.h"
#include "studio_lighting.h"
#include "textures.h"
#include "vec3f.h"

namespace edgebench::render {
namespace {

constexpr float kAmbient = 0.2f;
// Lights fixed to the camera (so every view is lit alike), as directions toward the light in
// camera axes (x right, y down, z forward): a key light above left, a fill light right.
constexpr float kLights[2][4] = {{-0.45f, -0.55f, -0.70f, 0.65f}, {0.70f, -0.10f, -0.70f, 0.25f}};
constexpr float kBackTint[3] = {0.90f, 0.15f, 0.35f};  // preview: back faces
constexpr float kWire[3] = {0.02f, 0.02f, 0.02f};      // preview: edges

using Vec = Vec3f;

constexpr float kPi = 3.14159265f;
constexpr float kDielectricSpecular = 0.04f;  // a dielectric's reflectance at normal incidence (glTF's)

// The studio tone curve: extended Reinhard with white point w, x (1 + x / w^2) / (1 + x),
// clamped to [0, 1] (linear w maps to 1).
float tone(float x, float white) {
  x = std::max(x, 0.0f);
  return std::min(x * (1 + x / (white * white)) / (1 + x), 1.0f);
}

// The 8-bit sRGB code of linear values 0, 1/16384, ..., 1. Output needs 1/4096 steps of
// linear input only above ~0.003; 16k entries are exact to the 8-bit rounding everywhere and
// avoid one pow() per channel.
const uint8_t* srgb_table() {
  static const auto table = [] {
    std::vector<uint8_t> t(16385);
    for (size_t i = 0; i < t.size(); ++i) {
      const double c = double(i) / 16384;
      const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
      t[i] = uint8_t(std::lround(std::clamp(s, 0.0, 1.0) * 255));
    }
    return t;
  }();
  return table.data();
}

uint8_t to_srgb8(const uint8_t* table, float linear) { return table[size_t(std::clamp(linear, 0.0f, 1.0f) * 16384 + 0.5f)]; }

// What shading needs of one view: the lamps in world axes and, per face, the side the camera
// sees and the light on it.
struct ViewShading {
  const Camera& cam;
  const RenderOptions& options;
  Vec lights[2];              // flat: the camera-fixed lamps, unit, world frame
  std::vector<uint8_t> back;  // per face: the camera sees its back (ObjectScene::Impl::light_faces)
  std::vector<float> light;   // flat, per face: the light it gets, turned toward the camera
  const SurfaceLighting* surface = nullptr;  // studio: shadows and sky occlusion
  Vec key{}, fill{};                         // studio: toward the suns, unit

  ViewShading(const Camera& c, const RenderOptions& o) : cam(c), options(o) {
    const StudioLights& l = o.lights;
    key = unit({l.key_direction[0], l.key_direction[1], l.key_direction[2]});
    fill = unit({l.fill_direction[0], l.fill_direction[1], l.fill_direction[2]});
    for (int i = 0; i < 2; ++i) {
      const float* l = kLights[i];
      float w[3];
      camera_to_world(c, l[0], l[1], l[2], w);
      const float len = length(Vec{w[0], w[1], w[2]});
      lights[i] = {w[0] / len, w[1] / len, w[2] / len};
    }
  }
};

}  // namespace

struct ObjectScene::Impl {
  Mesh mesh;
  EmbreeScene bvh;
  TextureSet textures;
  std::vector<float> face_normals;    // 3 per face, by its winding, unit; zero for a face of zero area
  std::vector<float> vertex_normals;      // per vertex, unit: the file's normals (empty: it has none)
  // Studio shading's view-independent light, made by the first studio view (studio_lighting.h).
  mutable std::once_flag lighting_once;
  mutable std::unique_ptr<SurfaceLighting> lighting;
  mutable RenderOptions lighting_options;
  std::vector<Vec> flat_albedo;   // per face: its one colour, or x < 0 when texture or vertex colours vary it
  std::vector<uint8_t> varying_albedo;  // per face: flat_albedo x < 0 (shading reads its hits' barycentrics)
  double bmin[3], bmax[3];

  Impl(Mesh m, std::vector<std::string>* warnings) : mesh(std::move(m)), bvh(mesh), textures(mesh, warnings) {
    // The loader gives white to meshes without vertex colours: multiplying by an interpolated
    // 1 would only add rounding (and a third of the shading time).
    if (std::all_of(mesh.colors.begin(), mesh.colors.end(), [](float c) { return c == 1.0f; })) mesh.colors.clear();
    for (int i = 0; i < 3; ++i) bmin[i] = std::numeric_limits<double>::infinity(), bmax[i] = -bmin[i];
    for (size_t v = 0; v < mesh.vertex_count(); ++v)
      for (int i = 0; i < 3; ++i) bmin[i] = std::min(bmin[i], double(mesh.positions[3 * v + i])), bmax[i] = std::max(bmax[i], double(mesh.positions[3 * v + i]));
    const float zero[3] = {0, 0, 0};
    edgebench::face_normals(mesh, zero, face_normals);  // in float, as the shading that reads them
    if (mesh.normals.size() == mesh.positions.size()) {
      vertex_normals.resize(mesh.normals.size());
      for (size_t i = 0; i + 2 < mesh.normals.size(); i += 3) {
        const Vec n = unit({mesh.normals[i], mesh.normals[i + 1], mesh.normals[i + 2]});
        vertex_normals[i] = n.x, vertex_normals[i + 1] = n.y, vertex_normals[i + 2] = n.z;
      }
    }
    flat_albedo.resize(mesh.face_count());
    varying_albedo.resize(mesh.face_count());
    for (size_t f = 0; f < mesh.face_count(); ++f) flat_albedo[f] = flat_color(f), varying_albedo[f] = flat_albedo[f].x < 0;
  }

  // The albedo of face f where it does not vary over the face (base_color's result at any
  // hit), else {-1, -1, -1}.
  Vec flat_color(size_t f) const {
    const size_t material = material_of(f);
    if (!mesh.colors.empty() || (material < mesh.materials.size() && textures.has_texture(material) && !mesh.uvs.empty()))
      return {-1, -1, -1};
    float rgb[3];
    base_color(Hit{unsigned(f)}, rgb);
    return {rgb[0], rgb[1], rgb[2]};
  }

  // Face f's material index; materials.size() when it has none.
  size_t material_of(size_t f) const { return f < mesh.face_material.size() ? mesh.face_material[f] : mesh.materials.size(); }

  Vec face_normal(size_t f) const { return {face_normals[3 * f], face_normals[3 * f + 1], face_normals[3 * f + 2]}; }

  Vec corner(size_t f, int k) const {
    const float* p = &mesh.positions[3 * size_t(mesh.faces[3 * f + k])];
    return {p[0], p[1], p[2]};
  }

  // Material colour at a hit: base colour x texture x vertex colour, linear.
  void base_color(const Hit& h, float out[3]) const {
    const float w[3] = {1 - h.u - h.v, h.u, h.v};
    const uint32_t* tri = &mesh.faces[3 * size_t(h.face)];
    float rgb[3] = {0.8f, 0.8f, 0.8f};
    const size_t material = material_of(h.face);
    if (material < mesh.materials.size()) {
      for (int c = 0; c < 3; ++c) rgb[c] = mesh.materials[material].base_color[c];
      if (textures.has_texture(material) && !mesh.uvs.empty()) {
        float uv[2] = {0, 0}, texel[4];
        for (int k = 0; k < 3; ++k) uv[0] += w[k] * mesh.uvs[2 * tri[k]], uv[1] += w[k] * mesh.uvs[2 * tri[k] + 1];
        textures.lookup(material, uv[0], uv[1], texel);
        for (int c = 0; c < 3; ++c) rgb[c] *= texel[c];
      }
    }
    if (!mesh.colors.empty())
      for (int c = 0; c < 3; ++c) rgb[c] *= w[0] * mesh.colors[4 * tri[0] + c] + w[1] * mesh.colors[4 * tri[1] + c] + w[2] * mesh.colors[4 * tri[2] + c];
    for (int c = 0; c < 3; ++c) out[c] = std::clamp(rgb[c], 0.0f, 1.0f);
  }

  // The studio model's shadows and sky occlusion, made on first use with these options' lights,
  // lattice cell and normals rule; a later view asking for others is refused (the lattice is
  // shared by the views of one object, possibly in parallel).
  const SurfaceLighting& surface_lighting(const RenderOptions& o) const {
    std::call_once(lighting_once, [&] {
      static const std::vector<float> none;
      lighting = std::make_unique<SurfaceLighting>(mesh, bvh, face_normals.data(), o.file_normals ? vertex_normals : none, o.lights,
                                                   o.lighting_cell);
      lighting_options = o;
    });
    const RenderOptions& first = lighting_options;
    if (std::memcmp(&first.lights, &o.lights, sizeof o.lights) != 0 || first.lighting_cell != o.lighting_cell ||
        first.file_normals != o.file_normals)
      throw std::invalid_argument("studio views of one object must share the lights, the lighting cell and the normals rule");
    return *lighting;
  }

  // Unit shading normal at a hit, on the side the camera sees: the file's vertex normals
  // interpolated (studio, where the file has them), else the face's own. Like Cycles, a hit on a
  // face's back turns both normals around.
  Vec shading_normal(const Hit& h, bool back, bool file_normals) const {
    Vec n = face_normal(h.face);
    if (file_normals && !vertex_normals.empty()) {
      const uint32_t* tri = &mesh.faces[3 * size_t(h.face)];
      const float w[3] = {1 - h.u - h.v, h.u, h.v};
      Vec s{0, 0, 0};
      for (int k = 0; k < 3; ++k) s = s + w[k] * Vec{vertex_normals[3 * tri[k]], vertex_normals[3 * tri[k] + 1], vertex_normals[3 * tri[k] + 2]};
      if (const Vec u = unit(s); dot(u, u) > 0) n = u;
    }
    return back ? -1.0f * n : n;
  }

  // Studio: the linear radiance at a hit. Lambert with (1 - metallic) of the albedo plus
  // Cycles' GGX with glTF's specular colour (0.04 for a dielectric, the albedo for a metal),
  // lit by the key sun (times its visibility), the fill sun and the sky: its diffuse light times
  // the share of it the point sees, and its reflection (the lobe's directional albedo) times the
  // same share (Cycles traces the reflected sky; the share stands in for that occlusion). A sun
  // below the face's own plane or the shading normal adds nothing.
  // The result is linear in the albedo: radiance = albedo x per_albedo + constant (the
  // dielectric's 0.04 specular), so the samples of one face in a pixel share one evaluation.
  struct StudioLight {
    float per_albedo, constant;
  };
  StudioLight studio_light(const Hit& h, const ViewShading& v) const {
    const RenderOptions& o = v.options;
    const bool back = v.back[h.face];
    const Vec ns = shading_normal(h, back, o.file_normals);
    const Vec ng = (back ? -1.0f : 1.0f) * face_normal(h.face);
    const float w0 = 1 - h.u - h.v;
    const Vec p = w0 * corner(h.face, 0) + h.u * corner(h.face, 1) + h.v * corner(h.face, 2);
    const Vec to_eye = unit(Vec{float(v.cam.origin[0]), float(v.cam.origin[1]), float(v.cam.origin[2])} - p);
    float key_visible = 0, sky_visible = 0;
    v.surface->at(h.face, back, h.u, h.v, key_visible, sky_visible);
    const size_t material = material_of(h.face);
    const float metallic = material < mesh.materials.size() ? mesh.materials[material].metallic : 0.0f;
    const float roughness = material < mesh.materials.size() ? mesh.materials[material].roughness : 0.5f;
    const float alpha = std::max(roughness * roughness, 1e-3f);
    const float nv = dot(ns, to_eye);
    float diffuse = o.lights.environment * sky_visible;
    float specular = nv > 0 ? o.lights.environment * sky_visible * ggx_directional_albedo(nv, alpha) : 0.0f;
    const Vec suns[2] = {v.key, v.fill};
    const float irradiance[2] = {o.lights.key_irradiance * key_visible, o.lights.fill_irradiance};
    for (int i = 0; i < 2; ++i) {
      const float nl = dot(ns, suns[i]);
      if (!(nl > 0) || !(dot(ng, suns[i]) > 0) || irradiance[i] == 0) continue;
      diffuse += irradiance[i] * nl / kPi;
      if (nv > 0) specular += irradiance[i] * ggx_reflection(nl, nv, std::max(dot(ns, unit(suns[i] + to_eye)), 0.0f), alpha);
    }
    return {(1 - metallic) * diffuse + metallic * specular, kDielectricSpecular * (1 - metallic) * specular};
  }

  // The albedo at a hit: the face's one colour where it does not vary, else base_color.
  void albedo_at(const Hit& h, float out[3]) const {
    const Vec& flat = flat_albedo[h.face];
    if (flat.x >= 0)
      out[0] = flat.x, out[1] = flat.y, out[2] = flat.z;
    else
      base_color(h, out);
  }

  // Distance from the hit to the face's nearest edge, in world units.
  float edge_distance(const Hit& h) const {
    const Vec a = corner(h.face, 0), b = corner(h.face, 1), c = corner(h.face, 2);
    float n[3];
    face_cross(mesh.positions.data(), &mesh.faces[3 * size_t(h.face)], n);
    const float twice_area = length(Vec{n[0], n[1], n[2]});
    const float w[3] = {1 - h.u - h.v, h.u, h.v};
    const float opposite[3] = {length(c - b), length(a - c), length(b - a)};
    float d = std::numeric_limits<float>::infinity();
    for (int k = 0; k < 3; ++k)
      if (opposite[k] > 0) d = std::min(d, w[k] * twice_area / opposite[k]);
    return d;
  }

  void light_faces(ViewShading& v) const;
  int shade_studio_pixel(const ViewShading& v, const Hit* hits, int spp, float color[3], float albedo[3]) const;
  void resolve(const ViewShading& v, const ViewVisibility& seen, const TileSamples& t, ViewImages& img) const;

  // Flat and preview: two-sided shading of one sample, the albedo times the light its face gets
  // (light_faces). Studio pixels are shaded by shade_studio_pixel.
  void shade(const Hit& h, const ViewShading& v, float color[3], float albedo[3]) const {
    const RenderOptions& o = v.options;
    const bool back = v.back[h.face];
    // The preview shows geometry and orientation: flat grey fronts, tinted backs, no texture.
    if (o.preview)
      for (int c = 0; c < 3; ++c) albedo[c] = back ? kBackTint[c] : 0.8f;
    else
      albedo_at(h, albedo);
    const float light = v.light[h.face];
    for (int c = 0; c < 3; ++c) color[c] = albedo[c] * light;
    if (o.preview && edge_distance(h) < 0.8f * h.t / float(v.cam.fx))  // h.t is the planar depth
      for (int c = 0; c < 3; ++c) color[c] = kWire[c];
  }
};

ObjectScene::ObjectScene(Mesh mesh, std::vector<std::string>* warnings)
    : impl_(std::make_unique<Impl>(std::move(mesh), warnings)) {}
ObjectScene::~ObjectScene() = default;
const double* ObjectScene::bbox_min() const { return impl_->bmin; }
const double* ObjectScene::bbox_max() const { return impl_->bmax; }



// Per face, once per view: whether the camera lies on its back side (then every ray that hits
// it sees its back: the sign of n . (corner - origin) is that of n . dir for each ray from the
// origin that hits it), and the light of the lamps on the side it shows (shading is flat, so
// the same for each of its samples).
void ObjectScene::Impl::light_faces(ViewShading& v) const {
  v.back.resize(mesh.face_count()), v.light.resize(mesh.face_count());
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const Vec a = corner(f, 0);
    Vec n = face_normal(f);
    v.back[f] = n.x * (a.x - v.cam.origin[0]) + n.y * (a.y - v.cam.origin[1]) + n.z * (a.z - v.cam.origin[2]) > 0;
    if (v.back[f]) n = {-n.x, -n.y, -n.z};
    float light = kAmbient;
    for (int i = 0; i < 2; ++i) light += kLights[i][3] * std::max(0.0f, dot(n, v.lights[i]));
    v.light[f] = light;
  }
}

// Studio: the sums of colour and albedo over a pixel's covered samples, and their count. The
// albedo is looked up per sample (textures stay anti-aliased); the light once per face the
// pixel's samples see (up to 8 faces; a ninth and later face per sample), at the mean of that
// face's samples' barycentrics (the light varies smoothly within a face, so this moves it by
// less than a pixel).
int ObjectScene::Impl::shade_studio_pixel(const ViewShading& v, const Hit* hits, int spp, float color[3], float albedo[3]) const {
  struct Group {
    unsigned face;
    int samples;
    float u, v, albedo[3];
  };
  constexpr int kGroups = 8;
  Group groups[kGroups];
  int group_count = 0, covered = 0;
  for (int s = 0; s < spp; ++s) {
    const Hit& h = hits[s];
    if (h.t < 0) continue;
    ++covered;
    float a[3];
    albedo_at(h, a);
    for (int k = 0; k < 3; ++k) albedo[k] += a[k];
    int g = 0;
    while (g < group_count && groups[g].face != h.face) ++g;
    if (g == group_count && group_count < kGroups) groups[group_count++] = {h.face, 0, 0, 0, {0, 0, 0}};
    if (g < group_count) {
      Group& x = groups[g];
      ++x.samples, x.u += h.u, x.v += h.v;
      for (int k = 0; k < 3; ++k) x.albedo[k] += a[k];
    } else {
      const StudioLight l = studio_light(h, v);
      for (int k = 0; k < 3; ++k) color[k] += a[k] * l.per_albedo + l.constant;
    }
  }
  for (int g = 0; g < group_count; ++g) {
    const Group& x = groups[g];
    Hit mean;
    mean.face = x.face, mean.u = x.u / float(x.samples), mean.v = x.v / float(x.samples), mean.t = 1;
    const StudioLight l = studio_light(mean, v);
    for (int k = 0; k < 3; ++k) color[k] += x.albedo[k] * l.per_albedo + float(x.samples) * l.constant;
  }
  return covered;
}

// Which ray of a pixel gives its normal and depth: the centre one (index base + spp) if it hits,
// else the covered sample nearest the centre in the image.
static size_t geometry_sample(const TileSamples& t, size_t base, int spp) {
  const size_t centre = base + size_t(spp);
  if (t.hits[centre].t >= 0) return centre;
  size_t best = centre;
  double best_distance = 3;
  for (size_t s = base; s < centre; ++s) {
    if (t.hits[s].t < 0) continue;
    const double dx = t.ox[s] - 0.5, dy = t.oy[s] - 0.5, d = dx * dx + dy * dy;
    if (d < best_distance) best_distance = d, best = s;
  }
  return best;
}

// The tile's pixels from its samples. Colour and albedo: the mean of the covered samples
// (straight alpha); normal and depth: the centre ray, or, when it misses a pixel some samples
// cover (a silhouette edge, a crack between triangles that do not share vertices), the covered
// sample nearest the centre. A pixel no colour sample covers has no depth either, even when its
// centre ray hits (a sliver between the jittered samples): alpha > 0 exactly where depth > 0,
// so masks from the PNG and from the EXR agree.
void ObjectScene::Impl::resolve(const ViewShading& v, const ViewVisibility& seen, const TileSamples& t, ViewImages& img) const {
  const int spp = v.options.spp;
  const bool studio = v.options.shading == Shading::studio && !v.options.preview;
  const float exposure = v.options.lights.exposure, white = v.options.lights.white;
  const uint8_t* srgb = srgb_table();
  uint8_t alpha[1025];  // per number of covered samples (spp <= 1024)
  for (int n = 0; n <= spp; ++n) alpha[n] = uint8_t(std::lround(255.0 * n / spp));
  for (int y = t.y0; y < t.y1; ++y)
    for (int x = t.x0; x < t.x1; ++x) {
      if (!t.pixel_resolved[t.pixel(x, y)]) continue;  // no triangle near: background
      const size_t base = t.at(x, y, 0, seen.samples_per_pixel()), p = size_t(y) * v.cam.width + x;
      float color[3] = {0, 0, 0}, albedo[3] = {0, 0, 0};
      int covered = 0;
      if (studio)
        covered = shade_studio_pixel(v, &t.hits[base], spp, color, albedo);
      else
        for (int s = 0; s < spp; ++s) {
          const Hit& h = t.hits[base + s];
          if (h.t < 0) continue;
          ++covered;
          float c[3], a[3];
          shade(h, v, c, a);
          for (int k = 0; k < 3; ++k) color[k] += c[k], albedo[k] += a[k];
        }
      if (covered > 0) {
        for (int k = 0; k < 3; ++k) {
          const float linear = color[k] / covered;
          img.color[4 * p + k] = to_srgb8(srgb, studio ? tone(exposure * linear, white) : linear);
          img.albedo[4 * p + k] = to_srgb8(srgb, albedo[k] / covered);
        }
        img.color[4 * p + 3] = img.albedo[4 * p + 3] = alpha[covered];
      }
      if (covered == 0) continue;
      const size_t g = geometry_sample(t, base, spp);
      const Hit& h = t.hits[g];
      if (h.t >= 0) {
        const Vec n = shading_normal(h, v.back[h.face], studio && v.options.file_normals);
        float* nd = &img.normal_depth[4 * p];
        nd[0] = -n.x, nd[1] = n.z, nd[2] = -n.y;  // SPEC 6 axis order
        nd[3] = seen.depth_at(h, x + t.ox[g], y + t.oy[g]);  // planar depth
      }
    }
}

ViewImages ObjectScene::render(const Camera& cam, const RenderOptions& o, RenderTimes* times) const {
  ViewImages img;
  render(cam, o, times, img);
  return img;
}

// All background: the drawn tiles of an image of the same size cleared, any other size made anew.
static void clear_images(int width, int height, ViewImages& img) {
  const size_t pixels = size_t(width) * height;
  if (img.width == width && img.height == height && img.color.size() == 4 * pixels && img.albedo.size() == 4 * pixels &&
      img.normal_depth.size() == 4 * pixels) {
    for (size_t i = 0; i + 3 < img.drawn.size(); i += 4)
      for (int y = img.drawn[i + 1]; y < img.drawn[i + 3]; ++y) {
        const size_t from = 4 * (size_t(y) * width + size_t(img.drawn[i])), to = 4 * (size_t(y) * width + size_t(img.drawn[i + 2]));
        std::fill(img.color.begin() + long(from), img.color.begin() + long(to), uint8_t(0));
        std::fill(img.albedo.begin() + long(from), img.albedo.begin() + long(to), uint8_t(0));
        std::fill(img.normal_depth.begin() + long(from), img.normal_depth.begin() + long(to), 0.0f);
      }
  } else {
    img.width = width, img.height = height;
    img.color.assign(4 * pixels, 0), img.albedo.assign(4 * pixels, 0), img.normal_depth.assign(4 * pixels, 0.0f);
  }
  img.drawn.clear();
}

void ObjectScene::render(const Camera& cam, const RenderOptions& o, RenderTimes* times, ViewImages& img) const {
  if (o.spp < 1 || o.spp > 1024) throw std::invalid_argument("spp must be 1..1024");
  clear_images(cam.width, cam.height, img);
  const bool studio = o.shading == Shading::studio && !o.preview;
  // Studio shading reads every hit's barycentrics (normals, position, lattice); flat only where
  // the albedo varies; the preview for its edges.
  const ViewVisibility seen(impl_->mesh, impl_->bvh, impl_->bmin, impl_->bmax, cam, o,
                            o.preview || studio ? nullptr : impl_->varying_albedo.data());
  if (seen.tiles() == 0) return;
  ViewShading v(cam, o);
  if (studio) v.surface = &impl_->surface_lighting(o);
  impl_->light_faces(v);
  std::mutex drawn_mutex;
  tbb::parallel_for(0, seen.tiles(), [&](int index) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    thread_local TileSamples t;  // its buffers grow once per thread, not once per tile
    const size_t samples = seen.resolve_tile(index, t);
    if (samples == 0) return;  // no triangle can reach the tile: it stays background
    const auto t1 = Clock::now();
    impl_->resolve(v, seen, t, img);
    {
      std::lock_guard<std::mutex> lock(drawn_mutex);
      img.drawn.insert(img.drawn.end(), {t.x0, t.y0, t.x1, t.y1});
    }
    if (times) {
      times->visibility_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
      times->samples += int64_t(samples);
      times->shade_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t1).count();
    }
  });
}

}  // namespace edgebench::render
