// Tracing and shading of one view: tiles of 16 x 16 pixels in parallel, each traced first
// (all its rays) and shaded second, so the two phases can be timed apart.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include "edgebench/core/random.h"
#include "edgebench/render/render.h"
#include "embree_scene.h"
#include "raster_visibility.h"
#include "textures.h"

namespace edgebench::render {
namespace {

constexpr int kTile = 16;
constexpr float kAmbient = 0.2f;
// Lights fixed to the camera (so every view is lit alike), as directions toward the light in
// camera axes (x right, y down, z forward): a key light above left, a fill light right.
constexpr float kLights[2][4] = {{-0.45f, -0.55f, -0.70f, 0.65f}, {0.70f, -0.10f, -0.70f, 0.25f}};
constexpr float kBackTint[3] = {0.90f, 0.15f, 0.35f};  // preview: back faces
constexpr float kWire[3] = {0.02f, 0.02f, 0.02f};      // preview: edges

struct Hit {
  unsigned face = 0;
  float u = 0, v = 0, t = -1;  // t < 0: miss
};

struct Vec {
  float x, y, z;
};
Vec operator-(Vec a, Vec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec cross(Vec a, Vec b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
float dot(Vec a, Vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
float length(Vec a) { return std::sqrt(dot(a, a)); }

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

struct PixelRect {
  int x0, y0, x1, y1;  // [x0, x1) x [y0, y1)
};

// Image position (u, v) of world point p (pixels, u right, v down); false when p is not in
// front of the camera (its projection is unbounded).
bool project(const Camera& c, const double p[3], double& u, double& v) {
  const double d[3] = {p[0] - c.origin[0], p[1] - c.origin[1], p[2] - c.origin[2]};
  const double z = d[0] * c.z[0] + d[1] * c.z[1] + d[2] * c.z[2];
  if (!(z > 1e-9)) return false;
  u = c.fx * (d[0] * c.x[0] + d[1] * c.x[1] + d[2] * c.x[2]) / z + c.cx;
  v = c.fy * (d[0] * c.y[0] + d[1] * c.y[1] + d[2] * c.y[2]) / z + c.cy;
  return true;
}

// Pixels the object's bounding box can cover; the whole image when a corner is not in front
// of the camera.
PixelRect projected_bbox(const Camera& c, const double* bmin, const double* bmax) {
  double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
  for (int corner = 0; corner < 8; ++corner) {
    double p[3], u, v;
    for (int i = 0; i < 3; ++i) p[i] = (corner >> i) & 1 ? bmax[i] : bmin[i];
    if (!project(c, p, u, v)) return {0, 0, c.width, c.height};
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
  auto clampi = [](double x, int hi) { return int(std::clamp(x, 0.0, double(hi))); };
  return {clampi(std::floor(u0) - 1, c.width), clampi(std::floor(v0) - 1, c.height), clampi(std::ceil(u1) + 1, c.width),
          clampi(std::ceil(v1) + 1, c.height)};
}

Vec camera_to_world(const Camera& c, double a, double b, double d) {
  return {float(c.x[0] * a + c.y[0] * b + c.z[0] * d), float(c.x[1] * a + c.y[1] * b + c.z[1] * d), float(c.x[2] * a + c.y[2] * b + c.z[2] * d)};
}

// Camera ray through image point (u, v), with the camera-frame direction (.., .., 1): the
// hit distance t is then the planar depth.
Vec ray_direction(const Camera& c, double u, double v) { return camera_to_world(c, (u - c.cx) / c.fx, (v - c.cy) / c.fy, 1); }

// What every tile of one view shares. The nearest face under each sample is found by
// rasterizing the faces' projections (`screen`, raster_visibility.h) where every vertex is in
// front of the camera, else by Embree rays. Rays are traced in fixed packets, so that a hit
// never depends on which other rays are traced (Embree breaks ties between triangles sharing
// an edge by the packet's traversal order): the jittered samples of `group` consecutive pixels
// of a tile row (16 rays where spp divides 16), and the centre rays of a tile row. A packet none
// of whose pixels a triangle can reach (`coverage`) is not traced (nor rasterized): its rays
// would all miss.
struct ViewSetup {
  const Camera& cam;
  const RenderOptions& options;
  PixelRect rect;
  int tiles_x, stratified, rays;  // rays per pixel: spp jittered + 1 through the centre (normal, depth)
  int group;                      // pixels whose samples share packets
  const uint8_t* coverage;        // per pixel of rect, row-major: a triangle may reach it
  const ScreenMesh* screen;       // null: trace with Embree
  float origin[3];
  Vec lights[2];                  // unit, world frame
  std::vector<uint8_t> back;      // per face: the camera sees its back (ObjectScene::Impl::light_faces)
  std::vector<float> light;       // per face: the light it gets, turned toward the camera

  ViewSetup(const Camera& c, const RenderOptions& o, PixelRect r, const uint8_t* cover, const ScreenMesh* s)
      : cam(c), options(o), rect(r), coverage(cover), screen(s) {
    tiles_x = (rect.x1 - rect.x0 + kTile - 1) / kTile;
    const int grid = int(std::lround(std::sqrt(double(o.spp))));
    stratified = grid * grid == o.spp ? grid : 0;
    rays = o.spp + 1;
    group = std::max(1, 16 / o.spp);
    for (int k = 0; k < 3; ++k) origin[k] = float(c.origin[k]);
    for (int i = 0; i < 2; ++i) {
      const float* l = kLights[i];
      const Vec w = camera_to_world(c, l[0], l[1], l[2]);
      const float len = length(w);
      lights[i] = {w.x / len, w.y / len, w.z / len};
    }
  }
};

struct Tile {
  int x0, y0, x1, y1;
  std::vector<double> ox, oy;  // per pixel (row-major within kTile x kTile), per ray: the sample's offset from the pixel's corner
  std::vector<Hit> hits;
  uint8_t samples_traced[kTile * kTile];  // per pixel: its group's sample packets are traced
  uint8_t centres_traced[kTile];          // per row: its centre packet is traced
  size_t pixel(int x, int y) const { return size_t((y - y0) * kTile + (x - x0)); }
  size_t at(int x, int y, int ray, int rays) const { return pixel(x, y) * rays + ray; }
};

// Which packets of the tile are traced (ViewSetup). Returns whether any is.
bool choose_packets(const ViewSetup& v, Tile& t) {
  const int width = v.rect.x1 - v.rect.x0;
  bool any = false;
  for (int y = t.y0; y < t.y1; ++y) {
    const uint8_t* row = v.coverage + size_t(y - v.rect.y0) * width - v.rect.x0;
    bool row_traced = false;
    for (int x = t.x0; x < t.x1; x += v.group) {
      const int end = std::min(x + v.group, t.x1);
      const bool traced = std::find(row + x, row + end, uint8_t(1)) != row + end;
      for (int i = x; i < end; ++i) t.samples_traced[t.pixel(i, y)] = traced;
      row_traced |= traced;
    }
    t.centres_traced[y - t.y0] = row_traced;
    any |= row_traced;
  }
  return any;
}

// Sample positions of the tile's traced packets: spp jittered samples (stratified on a k x k
// grid when spp = k^2, else uniform in the pixel), then the pixel centre. The jitter of a pixel
// is seeded by (seed, pixel), so images do not depend on how pixels are split among threads.
// The grid cell is counted, not divided out: an integer division per sample was a fifth of
// this loop.
void make_samples(const ViewSetup& v, Tile& t) {
  const int spp = v.options.spp, grid = v.stratified;
  const double cell = grid > 0 ? 1.0 / grid : 1.0;
  for (int y = t.y0; y < t.y1; ++y) {
    if (!t.centres_traced[y - t.y0]) continue;
    for (int x = t.x0; x < t.x1; ++x) {
      const size_t base = t.at(x, y, 0, v.rays);
      double* ox = &t.ox[base];
      double* oy = &t.oy[base];
      ox[spp] = oy[spp] = 0.5;
      if (!t.samples_traced[t.pixel(x, y)]) continue;
      Random r(v.options.seed ^ (uint64_t(y) * uint64_t(v.cam.width) + uint64_t(x)) * 0x9E3779B97F4A7C15ull);
      for (int s = 0, cx = 0, cy = 0; s < spp; ++s) {
        const double dx = r.uniform(), dy = r.uniform();
        ox[s] = grid > 0 ? (cx + dx) * cell : dx, oy[s] = grid > 0 ? (cy + dy) * cell : dy;
        if (grid > 0 && ++cx == grid) cx = 0, ++cy;
      }
    }
  }
}

}  // namespace

struct ObjectScene::Impl {
  Mesh mesh;
  EmbreeScene bvh;
  TextureSet textures;
  std::vector<Vec> face_normals;  // unit, counter-clockwise; zero for degenerate faces
  std::vector<Vec> flat_albedo;   // per face: its one colour, or x < 0 when texture or vertex colours vary it
  double bmin[3], bmax[3];

  Impl(Mesh m, std::vector<std::string>* warnings) : mesh(std::move(m)), bvh(mesh), textures(mesh, warnings) {
    // The loader gives white to meshes without vertex colours: multiplying by an interpolated
    // 1 would only add rounding (and a third of the shading time).
    if (std::all_of(mesh.colors.begin(), mesh.colors.end(), [](float c) { return c == 1.0f; })) mesh.colors.clear();
    for (int i = 0; i < 3; ++i) bmin[i] = std::numeric_limits<double>::infinity(), bmax[i] = -bmin[i];
    for (size_t v = 0; v < mesh.vertex_count(); ++v)
      for (int i = 0; i < 3; ++i) bmin[i] = std::min(bmin[i], double(mesh.positions[3 * v + i])), bmax[i] = std::max(bmax[i], double(mesh.positions[3 * v + i]));
    face_normals.resize(mesh.face_count());
    for (size_t f = 0; f < mesh.face_count(); ++f) {
      const Vec a = corner(f, 0), b = corner(f, 1), c = corner(f, 2);
      const Vec n = cross(b - a, c - a);
      const float len = length(n);
      face_normals[f] = len > 0 ? Vec{n.x / len, n.y / len, n.z / len} : Vec{0, 0, 0};
    }
    flat_albedo.resize(mesh.face_count());
    for (size_t f = 0; f < mesh.face_count(); ++f) flat_albedo[f] = flat_color(f);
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

  // Distance from the hit to the face's nearest edge, in world units.
  float edge_distance(const Hit& h) const {
    const Vec a = corner(h.face, 0), b = corner(h.face, 1), c = corner(h.face, 2);
    const float twice_area = length(cross(b - a, c - a));
    const float w[3] = {1 - h.u - h.v, h.u, h.v};
    const float opposite[3] = {length(c - b), length(a - c), length(b - a)};
    float d = std::numeric_limits<float>::infinity();
    for (int k = 0; k < 3; ++k)
      if (opposite[k] > 0) d = std::min(d, w[k] * twice_area / opposite[k]);
    return d;
  }

  std::vector<uint8_t> coverage(const Camera& c, const PixelRect& rect) const;
  void light_faces(ViewSetup& v) const;
  size_t trace(const ViewSetup& v, Tile& t) const;
  size_t rasterize(const ViewSetup& v, Tile& t) const;
  void resolve(const ViewSetup& v, const Tile& t, ViewImages& img) const;

  // Two-sided shading of one sample: the albedo times the light its face gets (light_faces).
  void shade(const Hit& h, const ViewSetup& v, float color[3], float albedo[3]) const {
    const RenderOptions& o = v.options;
    const bool back = v.back[h.face];
    // The preview shows geometry and orientation: flat grey fronts, tinted backs, no texture.
    const Vec& flat = flat_albedo[h.face];
    if (o.preview)
      for (int c = 0; c < 3; ++c) albedo[c] = back ? kBackTint[c] : 0.8f;
    else if (flat.x >= 0)
      albedo[0] = flat.x, albedo[1] = flat.y, albedo[2] = flat.z;
    else
      base_color(h, albedo);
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



// Which pixels of `rect` a triangle may reach: those within 1.5 pixels (in x and y) of a
// face's projection, half a pixel for the samples' spread and one of slack for rounding
// (Embree intersects in float). A ray through any other pixel misses every triangle, so its
// packet need not be traced and the images are the same bytes. All pixels when a vertex is not
// in front of the camera (its projection is unbounded). Cost: one projection per vertex and
// three edge tests per pixel of each face's grown bounding box, per view.
std::vector<uint8_t> ObjectScene::Impl::coverage(const Camera& c, const PixelRect& rect) const {
  constexpr double kReach = 1.5;
  const int width = rect.x1 - rect.x0, height = rect.y1 - rect.y0;
  std::vector<uint8_t> mask(size_t(width) * size_t(height), 0);
  std::vector<double> uv(2 * mesh.vertex_count());
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    const double p[3] = {mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]};
    if (!project(c, p, uv[2 * i], uv[2 * i + 1])) return std::vector<uint8_t>(mask.size(), 1);
  }
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const double* q[3];
    for (int k = 0; k < 3; ++k) q[k] = &uv[2 * size_t(mesh.faces[3 * f + k])];
    const double u0 = std::min({q[0][0], q[1][0], q[2][0]}), u1 = std::max({q[0][0], q[1][0], q[2][0]});
    const double v0 = std::min({q[0][1], q[1][1], q[2][1]}), v1 = std::max({q[0][1], q[1][1], q[2][1]});
    const int x0 = int(std::clamp(std::floor(u0 - kReach), double(rect.x0), double(rect.x1)));
    const int x1 = int(std::clamp(std::ceil(u1 + kReach), double(rect.x0), double(rect.x1)));
    const int y0 = int(std::clamp(std::floor(v0 - kReach), double(rect.y0), double(rect.y1)));
    const int y1 = int(std::clamp(std::ceil(v1 + kReach), double(rect.y0), double(rect.y1)));
    // Edge k: e(x, y) = a x + b y + c, >= 0 inside; a point within kReach of the pixel centre
    // in x and y moves e by at most kReach (|a| + |b|).
    const double area = (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[1][1] - q[0][1]) * (q[2][0] - q[0][0]);
    const double side = area > 0 ? 1 : area < 0 ? -1 : 0;  // 0: edge-on, the whole box is kept
    double a[3], b[3], e0[3], slack[3];
    for (int k = 0; k < 3; ++k) {
      const double* p = q[k];
      const double* n = q[(k + 1) % 3];
      a[k] = side * (p[1] - n[1]), b[k] = side * (n[0] - p[0]);
      e0[k] = side * (p[0] * n[1] - p[1] * n[0]);
      slack[k] = kReach * (std::abs(a[k]) + std::abs(b[k]));
    }
    for (int y = y0; y < y1; ++y) {
      uint8_t* row = &mask[size_t(y - rect.y0) * width - rect.x0];
      for (int x = x0; x < x1; ++x) {
        bool reached = true;
        for (int k = 0; k < 3; ++k) reached &= a[k] * (x + 0.5) + b[k] * (y + 0.5) + e0[k] >= -slack[k];
        row[x] |= uint8_t(reached);
      }
    }
  }
  return mask;
}

// Per face, once per view: whether the camera lies on its back side (then every ray that hits
// it sees its back: the sign of n . (corner - origin) is that of n . dir for each ray from the
// origin that hits it), and the light of the lamps on the side it shows (shading is flat, so
// the same for each of its samples).
void ObjectScene::Impl::light_faces(ViewSetup& v) const {
  v.back.resize(mesh.face_count()), v.light.resize(mesh.face_count());
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const Vec a = corner(f, 0);
    Vec n = face_normals[f];
    v.back[f] = n.x * (a.x - v.cam.origin[0]) + n.y * (a.y - v.cam.origin[1]) + n.z * (a.z - v.cam.origin[2]) > 0;
    if (v.back[f]) n = {-n.x, -n.y, -n.z};
    float light = kAmbient;
    for (int i = 0; i < 2; ++i) light += kLights[i][3] * std::max(0.0f, dot(n, v.lights[i]));
    v.light[f] = light;
  }
}

// Sample packets, then the row's centre packet (ViewSetup): 16 rays each where the group fills
// them. At 16 spp a sample packet is one pixel's samples, the most coherent rays there are
// (16 lanes, AVX-512 wide). Returns the number of rays traced.
size_t ObjectScene::Impl::trace(const ViewSetup& v, Tile& t) const {
  EmbreeScene::Packet p;
  size_t ray[16];
  int count = 0;
  size_t traced = 0;
  auto flush = [&] {
    traced += size_t(count);
    bvh.intersect16(v.origin, p, count);
    for (int i = 0; i < count; ++i) t.hits[ray[i]] = {p.face[i], p.u[i], p.v[i], p.t[i]};
    count = 0;
  };
  auto add = [&](int x, int y, size_t r) {
    const Vec d = ray_direction(v.cam, x + t.ox[r], y + t.oy[r]);
    p.dir_x[count] = d.x, p.dir_y[count] = d.y, p.dir_z[count] = d.z;
    ray[count++] = r;
    if (count == 16) flush();
  };
  for (int y = t.y0; y < t.y1; ++y) {
    if (!t.centres_traced[y - t.y0]) continue;
    for (int x = t.x0; x < t.x1; x += v.group) {
      if (!t.samples_traced[t.pixel(x, y)]) continue;
      for (int i = x; i < std::min(x + v.group, t.x1); ++i)
        for (int s = 0; s < v.options.spp; ++s) add(i, y, t.at(i, y, s, v.rays));
      if (count > 0) flush();
    }
    for (int x = t.x0; x < t.x1; ++x) add(x, y, t.at(x, y, v.options.spp, v.rays));
    if (count > 0) flush();
  }
  return traced;
}

// Colour and albedo: the mean of the covered samples (straight alpha); normal and depth: the
// centre ray, or, when it misses a pixel some samples cover (a silhouette edge, a crack
// between triangles that do not share vertices), the covered sample nearest the centre, so
// alpha > 0 always comes with a depth and a normal.
// Which ray of a pixel gives its normal and depth: the centre one (index base + spp) if it hits,
// else the covered sample nearest the centre in the image.
size_t geometry_sample(const Tile& t, size_t base, int spp) {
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

// The same hits as trace's (up to rounding and the face a sample exactly on a shared edge
// goes to) from the rasterized projection: the nearest face per sample; the barycentrics where
// shading reads them (textures, vertex colours, the preview's edges); the rasterizer's
// single-precision depth (resolve writes the plane's, in double precision, for the sample that
// gives the pixel its depth). Only the pixels whose samples are traced are rasterized. Returns
// the samples resolved.
size_t ObjectScene::Impl::rasterize(const ViewSetup& v, Tile& t) const {
  thread_local std::vector<uint32_t> faces;
  thread_local std::vector<float> inv_depth;
  faces.resize(t.hits.size()), inv_depth.resize(t.hits.size());
  const int tile_index = ((t.y0 - v.rect.y0) / kTile) * v.tiles_x + (t.x0 - v.rect.x0) / kTile;
  v.screen->nearest_faces(tile_index, t.x0, t.y0, t.x1, t.y1, t.samples_traced, t.ox.data(), t.oy.data(), v.rays, faces.data(),
                          inv_depth.data());
  const bool preview = v.options.preview;
  size_t resolved = 0;
  for (int y = t.y0; y < t.y1; ++y)
    for (int x = t.x0; x < t.x1; ++x) {
      if (!t.samples_traced[t.pixel(x, y)]) continue;
      resolved += size_t(v.rays);
      const size_t base = t.at(x, y, 0, v.rays);
      for (size_t r = base; r < base + size_t(v.rays); ++r) {
        Hit& h = t.hits[r];
        h = {faces[r], 0, 0, faces[r] == kNoFace ? -1.0f : 1.0f / inv_depth[r]};
        if (h.face != kNoFace && (preview || flat_albedo[h.face].x < 0)) v.screen->barycentrics_at(h.face, x + t.ox[r], y + t.oy[r], h.u, h.v);
      }
    }
  return resolved;
}

void ObjectScene::Impl::resolve(const ViewSetup& v, const Tile& t, ViewImages& img) const {
  const int spp = v.options.spp;
  const uint8_t* srgb = srgb_table();
  uint8_t alpha[1025];  // per number of covered samples (spp <= 1024)
  for (int n = 0; n <= spp; ++n) alpha[n] = uint8_t(std::lround(255.0 * n / spp));
  for (int y = t.y0; y < t.y1; ++y)
    for (int x = t.x0; x < t.x1; ++x) {
      if (!t.samples_traced[t.pixel(x, y)]) continue;  // no triangle near: background
      const size_t base = t.at(x, y, 0, v.rays), p = size_t(y) * v.cam.width + x;
      float color[3] = {0, 0, 0}, albedo[3] = {0, 0, 0};
      int covered = 0;
      for (int s = 0; s < spp; ++s) {
        const Hit& h = t.hits[base + s];
        if (h.t < 0) continue;
        ++covered;
        float c[3], a[3];
        shade(h, v, c, a);
        for (int k = 0; k < 3; ++k) color[k] += c[k], albedo[k] += a[k];
      }
      if (covered > 0) {
        for (int k = 0; k < 3; ++k)
          img.color[4 * p + k] = to_srgb8(srgb, color[k] / covered), img.albedo[4 * p + k] = to_srgb8(srgb, albedo[k] / covered);
        img.color[4 * p + 3] = img.albedo[4 * p + 3] = alpha[covered];
      }
      const size_t g = geometry_sample(t, base, spp);
      const Hit& h = t.hits[g];
      if (h.t >= 0) {
        Vec n = face_normals[h.face];
        if (v.back[h.face]) n = {-n.x, -n.y, -n.z};
        float* nd = &img.normal_depth[4 * p];
        nd[0] = -n.x, nd[1] = n.z, nd[2] = -n.y;  // SPEC 6 axis order
        nd[3] = v.screen ? v.screen->depth_at(h.face, x + t.ox[g], y + t.oy[g]) : h.t;  // planar depth; the plane's when rasterized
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
  const PixelRect rect = projected_bbox(cam, impl_->bmin, impl_->bmax);
  if (rect.x1 <= rect.x0 || rect.y1 <= rect.y0) return;
  const std::vector<uint8_t> coverage = impl_->coverage(cam, rect);
  ScreenMesh screen;
  const bool rasterized = !o.trace_only && screen.build(impl_->mesh, cam, rect.x0, rect.y0, rect.x1, rect.y1, kTile);
  ViewSetup v(cam, o, rect, coverage.data(), rasterized ? &screen : nullptr);
  impl_->light_faces(v);
  std::mutex drawn_mutex;
  const int tiles_y = (rect.y1 - rect.y0 + kTile - 1) / kTile, tiles = v.tiles_x * tiles_y;
  tbb::parallel_for(0, tiles, [&](int index) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    thread_local Tile t;  // its buffers grow once per thread, not once per tile
    t.x0 = rect.x0 + (index % v.tiles_x) * kTile, t.y0 = rect.y0 + (index / v.tiles_x) * kTile;
    t.x1 = std::min(t.x0 + kTile, rect.x1), t.y1 = std::min(t.y0 + kTile, rect.y1);
    if (!choose_packets(v, t)) return;  // every ray would miss: the tile stays background
    t.ox.resize(size_t(kTile) * kTile * v.rays);  // every entry a tile uses is written by make_samples and trace
    t.oy.resize(t.ox.size());
    t.hits.resize(t.ox.size());
    make_samples(v, t);
    const size_t rays = v.screen ? impl_->rasterize(v, t) : impl_->trace(v, t);
    const auto t1 = Clock::now();
    impl_->resolve(v, t, img);
    {
      std::lock_guard<std::mutex> lock(drawn_mutex);
      img.drawn.insert(img.drawn.end(), {t.x0, t.y0, t.x1, t.y1});
    }
    if (times) {
      times->trace_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
      times->rays += int64_t(rays);
      times->shade_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t1).count();
    }
  });
}

}  // namespace edgebench::render
