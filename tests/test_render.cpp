// Renderer: analytic silhouettes, depths and normals; the 40-view layout and camera JSON;
// textures through GLB and glTF; bad input in a batch; determinism over thread counts.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "edgebench/batch/inputs.h"
#include "edgebench/batch/tar_file.h"
#include "edgebench/load/load.h"
#include "edgebench/load/load_isolated.h"
#include "edgebench/load/write.h"
#include "edgebench/core/orient.h"
#include "edgebench/core/quantize.h"
#include "edgebench/render/batch.h"
#include "edgebench/render/camera.h"
#include "edgebench/render/render.h"
#include "image_files.h"
#include "test_meshes.h"
#include "textures.h"

namespace edgebench::render {
namespace {
namespace fs = std::filesystem;
using testing::folder_contents;
using testing::read_file;
using testing::run_cli;
constexpr double kPi = 3.14159265358979323846;

fs::path tmp_dir(const std::string& name) { return testing::scratch("render-" + name); }

// Axis-aligned cube [-h, h]^3 with outward (counter-clockwise) faces, in the render frame.
Mesh cube(float h = 0.5f) {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.positions.insert(m.positions.end(), {i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h});
  m.faces = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  return m;
}

Camera camera_at(double x, double y, double z, int res = 512) {
  const double origin[3] = {x, y, z}, target[3] = {0, 0, 0};
  const double up_z[3] = {0, 0, 1}, up_y[3] = {0, 1, 0};
  return look_at(origin, target, x == 0 && y == 0 ? up_y : up_z, res);
}

double coverage(const ViewImages& v) {
  double sum = 0;
  for (size_t p = 0; p < size_t(v.width) * v.height; ++p) sum += v.color[4 * p + 3] / 255.0;
  return sum;
}

const float* nd_at(const ViewImages& v, int x, int y) { return &v.normal_depth[4 * (size_t(y) * v.width + x)]; }

TEST(RenderLayout, FortyViewsHaveTheDocumentedAzimuthsAndElevations) {
  const auto views = parse_views("all");
  ASSERT_EQ(views.size(), 40u);
  const auto cams = make_view_cameras(views, "obj", {});
  for (int k = 0; k < 24; ++k) EXPECT_DOUBLE_EQ(cams[k].azimuth_deg, 15.0 * k);
  for (int k = 27; k < 39; ++k) EXPECT_DOUBLE_EQ(cams[k].azimuth_deg, 30.0 * (k - 27));
  EXPECT_DOUBLE_EQ(cams[25].elevation_deg, 90.0);
  EXPECT_DOUBLE_EQ(cams[26].elevation_deg, -90.0);
  // Position agrees with azimuth/elevation; view 18 (EdgeRunner's relative azimuth 0) looks at the front (-Y side).
  for (const Camera& c : cams) {
    const double az = c.azimuth_deg * kPi / 180, el = c.elevation_deg * kPi / 180;
    if (std::abs(c.elevation_deg) != 90) {
      EXPECT_NEAR(c.origin[0], c.distance * std::cos(el) * std::cos(az), 1e-12);
      EXPECT_NEAR(c.origin[1], c.distance * std::cos(el) * std::sin(az), 1e-12);
    }
    EXPECT_NEAR(c.origin[2], c.distance * std::sin(el), 1e-12);
  }
  EXPECT_NEAR(cams[18].origin[1], -cams[18].distance * std::cos(20 * kPi / 180), 1e-12);
  EXPECT_NEAR(std::fmod(cams[18].azimuth_deg + 90, 360), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(cams[0].fx, 512 * 50.0 / 36.0);
  EXPECT_NEAR(2 * std::atan(256 / cams[0].fx) * 180 / kPi, 39.598, 1e-3);
}

TEST(RenderLayout, DuplicateViewsRepeatTheirPoseExactly) {
  ViewLayoutOptions o;
  o.random_elevation = true, o.distance_min = 1.5, o.distance_max = 2.5, o.seed = 7;
  const auto cams = make_view_cameras(parse_views("all"), "some/uid", o);
  for (auto [dup, of] : {std::pair{24, 0}, std::pair{39, 27}}) {
    EXPECT_EQ(std::memcmp(cams[dup].origin, cams[of].origin, sizeof cams[of].origin), 0);
    EXPECT_EQ(std::memcmp(cams[dup].z, cams[of].z, sizeof cams[of].z), 0);
    EXPECT_EQ(cams[dup].elevation_deg, cams[of].elevation_deg);
  }
  for (int k = 0; k < 24; ++k) EXPECT_TRUE(cams[k].elevation_deg >= 5 && cams[k].elevation_deg <= 30) << k;
  for (int k = 27; k < 40; ++k) EXPECT_TRUE(cams[k].elevation_deg >= -5 && cams[k].elevation_deg <= 5) << k;
  EXPECT_NE(cams[1].elevation_deg, cams[2].elevation_deg);
  EXPECT_TRUE(cams[0].distance >= 1.5 && cams[0].distance <= 2.5);
  // Seeded per object: the same uid draws the same, another uid draws differently.
  EXPECT_EQ(make_view_cameras({5}, "some/uid", o)[0].elevation_deg, cams[5].elevation_deg);
  EXPECT_NE(make_view_cameras({5}, "other", o)[0].elevation_deg, cams[5].elevation_deg);
}

TEST(RenderLayout, ViewListsParseAndBadOnesAreRefused) {
  EXPECT_EQ(parse_views("front"), (std::vector<int>{12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 33, 34, 35, 36, 37, 38, 39}));
  EXPECT_EQ(parse_views("0,5,12-14"), (std::vector<int>{0, 5, 12, 13, 14}));
  for (const char* bad : {"40", "-1", "3-1", "a", "1,,2", "5-", ""}) EXPECT_THROW(parse_views(bad), std::invalid_argument) << bad;
}

TEST(RenderAnalytic, CubeSilhouetteDepthAndNormalMatchTheGeometry) {
  const ObjectScene scene(cube(), nullptr);
  const double d = 2.0;
  const Camera cam = camera_at(0, -d, 0);
  const ViewImages v = scene.render(cam, {});
  const double half = cam.fx * 0.5 / (d - 0.5);  // the front face's half-width in pixels
  const double area = 4 * half * half, perimeter = 8 * half;
  EXPECT_NEAR(coverage(v), area, 0.05 * perimeter);
  // Edges: the first covered pixel centre of the middle row lies within a pixel of the analytic edge.
  int first = -1;
  for (int x = 0; x < 512 && first < 0; ++x)
    if (nd_at(v, x, 256)[3] > 0) first = x;
  EXPECT_NEAR(first + 0.5, 256 - half, 1.0);
  // Every pixel centre on the front face: planar depth d - 0.5, normal -Y stored as (-X, +Z, -Y) = (0, 0, 1).
  for (int y = int(257 - half) + 1; y < int(256 + half) - 1; y += 7)
    for (int x = int(257 - half) + 1; x < int(256 + half) - 1; x += 7) {
      const float* nd = nd_at(v, x, y);
      ASSERT_NEAR(nd[3], d - 0.5, 1e-4) << x << "," << y;
      ASSERT_NEAR(nd[0], 0, 1e-6);
      ASSERT_NEAR(nd[1], 0, 1e-6);
      ASSERT_NEAR(nd[2], 1, 1e-6);
    }
  EXPECT_EQ(nd_at(v, 2, 2)[3], 0.0f);  // background
  EXPECT_EQ(v.color[3], 0);
}

TEST(RenderAnalytic, CubeFacesEncodeNormalsInTheDatasetAxisOrder) {
  const ObjectScene scene(cube(), nullptr);
  struct Case {
    double cam[3];
    float expected[3];  // (-X, +Z, -Y) of the face's outward normal
  };
  const Case cases[] = {{{2, 0, 0}, {-1, 0, 0}}, {{-2, 0, 0}, {1, 0, 0}}, {{0, 2, 0}, {0, 0, -1}},
                        {{0, -2, 0}, {0, 0, 1}}, {{0, 0, 2}, {0, 1, 0}},  {{0, 0, -2}, {0, -1, 0}}};
  for (const Case& c : cases) {
    const ViewImages v = scene.render(camera_at(c.cam[0], c.cam[1], c.cam[2]), {.spp = 1});
    const float* nd = nd_at(v, 256, 256);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(nd[k], c.expected[k], 1e-6) << c.cam[0] << c.cam[1] << c.cam[2];
    EXPECT_NEAR(nd[3], 1.5, 1e-4);
  }
}

TEST(RenderAnalytic, SphereSilhouetteAndDepthMatchTheSphere) {
  const float r = 0.5f;
  const double d = 2.5;
  const ObjectScene scene(testing::uv_sphere(r, 128, 128), nullptr);
  const ViewImages v = scene.render(camera_at(0, -d, 0), {});
  const double rho = focal_pixels(512) * r / std::sqrt(d * d - r * r);  // image radius of the tangent cone
  // The tessellation is inscribed: its silhouette lies within 0.05% of the radius inside the circle.
  EXPECT_NEAR(coverage(v), kPi * rho * rho * (1 - 0.0005), 0.05 * 2 * kPi * rho);
  const float* centre = nd_at(v, 256, 256);
  EXPECT_NEAR(centre[3], d - r, 1e-4);
  EXPECT_NEAR(centre[2], 1.0, 1e-3);
  // Off-centre: depth of the sphere along the pixel's ray, planar.
  const Camera cam = camera_at(0, -d, 0);
  for (int x : {300, 350, 380}) {
    const double a = (x + 0.5 - 256) / cam.fx, b = 0.5 / cam.fx;  // ray (a, b, 1) in camera axes
    const double len2 = a * a + b * b + 1;
    const double t = (d - std::sqrt(d * d - len2 * (d * d - r * r))) / len2;  // nearest root, planar
    EXPECT_NEAR(nd_at(v, x, 256)[3], t, 2e-3 * t) << x;
  }
}

TEST(RenderCameraJson, WrittenCamerasProjectVerticesOntoTheSilhouette) {
  const fs::path dir = tmp_dir("json");
  const ObjectScene scene(testing::uv_sphere(0.45f, 12, 16), nullptr);
  ViewLayoutOptions layout;
  layout.random_elevation = true, layout.seed = 3, layout.resolution = 256;
  for (const Camera& cam : make_view_cameras(parse_views("0,7,25,26,33"), "x", layout)) {
    const ViewImages v = scene.render(cam, {});
    write_view(dir.string(), cam.view, cam, v, scene);
    char name[16];
    std::snprintf(name, sizeof name, "%05d", cam.view);
    const Camera back = camera_from_json(read_file(dir / (std::string(name) + ".json")), 512);
    EXPECT_EQ(back.width, 256);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(back.origin[k], cam.origin[k], 1e-12);
      EXPECT_NEAR(back.z[k], cam.z[k], 1e-12);
    }
    EXPECT_NEAR(back.fx, cam.fx, 1e-9);
    // Read the PNG back and project every vertex with the camera read from the JSON.
    auto in = OIIO::ImageInput::open((dir / (std::string(name) + ".png")).string());
    ASSERT_TRUE(in);
    std::vector<uint8_t> png(size_t(256) * 256 * 4);
    ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, png.data()));
    const Mesh s = testing::uv_sphere(0.45f, 12, 16);
    for (size_t i = 0; i < s.vertex_count(); ++i) {
      double p[3], q[3] = {0, 0, 0};
      for (int k = 0; k < 3; ++k) p[k] = s.positions[3 * i + k] - back.origin[k];
      for (int k = 0; k < 3; ++k) q[0] += p[k] * back.x[k], q[1] += p[k] * back.y[k], q[2] += p[k] * back.z[k];
      const int u = int(std::floor(back.fx * q[0] / q[2] + back.cx)), w = int(std::floor(back.fy * q[1] / q[2] + back.cy));
      int alpha = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (u + dx >= 0 && u + dx < 256 && w + dy >= 0 && w + dy < 256) alpha = std::max<int>(alpha, png[4 * ((w + dy) * 256 + u + dx) + 3]);
      ASSERT_GT(alpha, 0) << "view " << cam.view << " vertex " << i;
    }
  }
}

TEST(RenderCameraJson, MalformedCameraFilesAreRefused) {
  const double bmin[3] = {-0.5, -0.5, -0.5}, bmax[3] = {0.5, 0.5, 0.5};
  const std::string good = camera_to_json(camera_at(0, -2, 0), bmin, bmax);
  EXPECT_NO_THROW(camera_from_json(good, 512));
  auto with = [&](const std::string& key, const nlohmann::json& value) {
    nlohmann::json j = nlohmann::json::parse(good);
    if (value.is_null()) j.erase(key); else j[key] = value;
    return j.dump();
  };
  EXPECT_THROW(camera_from_json("not json", 512), std::invalid_argument);
  EXPECT_THROW(camera_from_json("[1,2,3]", 512), std::invalid_argument);
  EXPECT_THROW(camera_from_json(with("origin", nullptr), 512), std::invalid_argument);
  EXPECT_THROW(camera_from_json(with("x", {1, 0}), 512), std::invalid_argument);
  EXPECT_THROW(camera_from_json(with("x", {2, 0, 0}), 512), std::invalid_argument);
  EXPECT_THROW(camera_from_json(with("y", {0, 0, 1}), 512), std::invalid_argument);  // left-handed
  EXPECT_THROW(camera_from_json(with("x_fov", 0), 512), std::invalid_argument);
  EXPECT_THROW(camera_from_json(with("y_fov", "wide"), 512), std::invalid_argument);
  EXPECT_THROW(camera_from_json(with("width", 1e12), 512), std::invalid_argument);
  EXPECT_THROW(camera_from_json(with("width", 0.5), 512), std::invalid_argument);
}

// --- textures --------------------------------------------------------------------------

// A 64 x 64 texture: top-left red, top-right green, bottom-left blue, bottom-right white.
std::vector<uint8_t> quadrant_texture() {
  std::vector<uint8_t> t(64 * 64 * 4);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const uint8_t colors[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 255}};
      const uint8_t* c = colors[(y >= 32) * 2 + (x >= 32)];
      for (int k = 0; k < 3; ++k) t[4 * (y * 64 + x) + k] = c[k];
      t[4 * (y * 64 + x) + 3] = 255;
    }
  return t;
}

// A unit quad facing glTF's front (+Z), UV (0, 0) at its top-left corner as glTF defines.
nlohmann::json quad_gltf(const nlohmann::json& image, size_t png_bytes, const std::string& buffer_uri) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
    "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
    "textures": [{"source": 0}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-0.5, -0.5, 0], "max": [0.5, 0.5, 0]},
      {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
      {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}],
    "bufferViews": [
      {"buffer": 0, "byteOffset": 0, "byteLength": 48},
      {"buffer": 0, "byteOffset": 48, "byteLength": 32},
      {"buffer": 0, "byteOffset": 80, "byteLength": 12}]
  })");
  j["images"] = nlohmann::json::array({image});
  j["buffers"] = nlohmann::json::array({{{"byteLength", 92 + png_bytes}}});
  if (!buffer_uri.empty()) j["buffers"][0]["uri"] = buffer_uri;
  if (png_bytes) j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 92}, {"byteLength", png_bytes}});
  return j;
}

std::string quad_geometry() {
  const float pos[12] = {-0.5f, 0.5f, 0, 0.5f, 0.5f, 0, 0.5f, -0.5f, 0, -0.5f, -0.5f, 0};
  const float uv[8] = {0, 0, 1, 0, 1, 1, 0, 1};
  const uint16_t idx[6] = {0, 3, 2, 0, 2, 1};
  std::string bin(reinterpret_cast<const char*>(pos), sizeof pos);
  bin.append(reinterpret_cast<const char*>(uv), sizeof uv);
  bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
  return bin;  // 92 bytes
}

void write_glb(const fs::path& path, const std::string& png) {
  std::string json = quad_gltf({{"bufferView", 3}, {"mimeType", "image/png"}}, png.size(), "").dump();
  std::string bin = quad_geometry() + png;
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin += '\0';
  auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string glb = u32(0x46546C67) + u32(2) + u32(uint32_t(12 + 8 + json.size() + 8 + bin.size())) + u32(uint32_t(json.size())) +
                          u32(0x4E4F534A) + json + u32(uint32_t(bin.size())) + u32(0x004E4942) + bin;
  std::ofstream(path, std::ios::binary) << glb;
}

void write_gltf(const fs::path& path, const std::string& texture_uri) {
  std::ofstream(path.parent_path() / "quad.bin", std::ios::binary) << quad_geometry();
  std::ofstream(path) << quad_gltf({{"uri", texture_uri}}, 0, "quad.bin").dump();
}

// The albedo's four quadrants, seen from the front, show the texture's four quadrants.
void expect_quadrants(const ViewImages& v) {
  const int q = v.width / 4;
  const uint8_t* tl = &v.albedo[4 * (size_t(q) * v.width + q)];
  const uint8_t* tr = &v.albedo[4 * (size_t(q) * v.width + 3 * q)];
  const uint8_t* bl = &v.albedo[4 * (size_t(3 * q) * v.width + q)];
  const uint8_t* br = &v.albedo[4 * (size_t(3 * q) * v.width + 3 * q)];
  EXPECT_TRUE(tl[0] > 200 && tl[1] < 30 && tl[2] < 30) << int(tl[0]) << "," << int(tl[1]) << "," << int(tl[2]);
  EXPECT_TRUE(tr[1] > 200 && tr[0] < 30 && tr[2] < 30) << int(tr[0]) << "," << int(tr[1]) << "," << int(tr[2]);
  EXPECT_TRUE(bl[2] > 200 && bl[0] < 30 && bl[1] < 30) << int(bl[0]) << "," << int(bl[1]) << "," << int(bl[2]);
  EXPECT_TRUE(br[0] > 200 && br[1] > 200 && br[2] > 200);
}

// Distance at which the unit quad fills the image exactly.
Camera quad_camera() {
  Camera c = camera_at(0, -focal_pixels(256) / 256 * 0.5 * 2, 0, 256);
  return c;
}

TEST(RenderTexture, EmbeddedGlbTextureIsRenderedNotGrey) {
  const fs::path dir = tmp_dir("glb");
  write_png((dir / "tex.png").string(), 64, 64, quadrant_texture());
  write_glb(dir / "quad.glb", read_file(dir / "tex.png"));
  fs::remove(dir / "tex.png");  // the GLB holds its own copy
  Mesh m = load_mesh((dir / "quad.glb").string());
  ASSERT_EQ(m.images.size(), 1u);
  ASSERT_EQ(m.materials.at(0).texture_image, 0);
  std::vector<std::string> warnings;
  const ObjectScene scene(to_render_frame(std::move(m)), &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  expect_quadrants(scene.render(quad_camera(), {}));
}

TEST(RenderTexture, GltfTextureFileIsRendered) {
  const fs::path dir = tmp_dir("gltf");
  write_png((dir / "tex.png").string(), 64, 64, quadrant_texture());
  write_gltf(dir / "quad.gltf", "tex.png");
  std::vector<std::string> warnings;
  const ObjectScene scene(to_render_frame(load_mesh((dir / "quad.gltf").string())), &warnings);
  EXPECT_TRUE(warnings.empty());
  expect_quadrants(scene.render(quad_camera(), {}));
}

TEST(RenderTexture, MissingBrokenOrOutsideTexturesFallBackToTheBaseColourWithAWarning) {
  const fs::path root = tmp_dir("badtex");
  std::ofstream(root / "secret.png") << "not reachable";
  int case_number = 0;
  for (const std::string uri : {"missing.png", "../secret.png", "broken.png"}) {
    const fs::path dir = root / std::to_string(case_number++);
    fs::create_directories(dir);
    std::ofstream(dir / "broken.png") << "this is not a PNG";
    write_gltf(dir / "quad.gltf", uri);
    std::vector<std::string> warnings;
    const ObjectScene scene(to_render_frame(load_mesh((dir / "quad.gltf").string())), &warnings);
    ASSERT_EQ(warnings.size(), 1u) << uri;
    EXPECT_NE(warnings[0].find(uri), std::string::npos) << warnings[0];
    const ViewImages v = scene.render(quad_camera(), {});
    const uint8_t* centre = &v.albedo[4 * (128 * 256 + 128)];
    EXPECT_TRUE(centre[0] == centre[1] && centre[1] == centre[2] && centre[3] == 255) << uri;  // grey/white, opaque
  }
}

// --- preview, batch, CLI --------------------------------------------------------------

TEST(RenderPreview, BackFacesAreTintedAndEdgesDrawn) {
  Mesh m = cube();
  std::swap(m.faces[3 * 0 + 1], m.faces[3 * 0 + 2]);  // flip both triangles of the -Z face
  std::swap(m.faces[3 * 1 + 1], m.faces[3 * 1 + 2]);
  const ObjectScene scene(std::move(m), nullptr);
  // Camera below (-Z) sees the flipped face; camera at +Z sees a correct one.
  const ViewImages below = scene.render(camera_at(0, 0, -2), {.spp = 1, .preview = true});
  const ViewImages above = scene.render(camera_at(0, 0, 2), {.spp = 1, .preview = true});
  const auto at = [](const ViewImages& v, int x, int y) { return &v.color[4 * (size_t(y) * v.width + x)]; };
  const uint8_t* tinted = at(below, 300, 220);
  const uint8_t* grey = at(above, 300, 220);
  EXPECT_GT(tinted[0], tinted[1] + 60);
  EXPECT_EQ(grey[0], grey[1]);
  EXPECT_GT(grey[0], 100);
  // The diagonal edge of the face's two triangles runs through the image centre.
  int darkest = 255;
  for (int y = 255; y <= 257; ++y)
    for (int x = 255; x <= 257; ++x) darkest = std::min<int>(darkest, at(above, x, y)[0]);
  EXPECT_LT(darkest, 40);
}

// An inside-out asset (issue 16, a mirrored export): its previews show back faces everywhere;
// after orient "outward" not one pixel is tinted.
TEST(RenderPreview, OrientOutwardRemovesTheBackFaceTintOfAnInsideOutMesh) {
  Mesh inside_out = dequantize_mesh(testing::lattice_sphere(12, 18));
  for (size_t f = 0; f < inside_out.face_count(); ++f) std::swap(inside_out.faces[3 * f + 1], inside_out.faces[3 * f + 2]);
  Mesh repaired = inside_out;
  ASSERT_EQ(orient_mesh(repaired, OrientMode::Outward).flipped_faces, repaired.face_count());
  auto tinted_pixels = [](const Mesh& m) {
    const ObjectScene scene(to_render_frame(m), nullptr);
    size_t tinted = 0, covered = 0;
    for (const auto& c : {camera_at(0, -2.6, 0.8, 128), camera_at(2.6, 0, 0, 128), camera_at(0, 0, 2.6, 128)}) {
      const ViewImages v = scene.render(c, {.spp = 1, .preview = true});
      for (size_t p = 0; p < v.color.size(); p += 4) {
        covered += v.color[p + 3] > 0;
        tinted += v.color[p + 3] > 0 && v.color[p] > v.color[p + 1] + 60;
      }
    }
    return std::make_pair(tinted, covered);
  };
  const auto [before, covered] = tinted_pixels(inside_out);
  const auto [after, covered_after] = tinted_pixels(repaired);
  EXPECT_GT(before, covered / 2) << "inside-out: the camera sees back faces";
  EXPECT_EQ(after, 0u);
  EXPECT_EQ(covered_after, covered);
}

TEST(RenderBatch, BadInputsAreLoggedAndTheBatchGoesOn) {
  const fs::path in = tmp_dir("batch-in"), out = tmp_dir("batch-out");
  write_png((in / "tex.png").string(), 64, 64, quadrant_texture());
  write_gltf(in / "good.gltf", "tex.png");
  std::ofstream(in / "garbage.obj") << "\x7f\x45garbage\n v 1 2\n f 9 9 9\n";
  std::ofstream(in / "truncated.ply") << "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\n";
  const auto r = run_cli("render --input " + in.string() + " --out " + out.string() + " --views 18,25 --res 64 --quiet");
  EXPECT_EQ(r.code, 0) << r.output;
  const auto index = nlohmann::json::parse(read_file(out / "index.json"));
  ASSERT_EQ(index["objects"].size(), 1u);
  EXPECT_EQ(index["objects"][0]["uid"], "good.gltf");
  for (const char* f : {"00018.png", "00018_albedo.png", "00018_nd.exr", "00018.json", "00025.png"})
    EXPECT_TRUE(fs::exists(out / "good.gltf" / f)) << f;
  const std::string failures = read_file(out / "failures.jsonl");
  EXPECT_NE(failures.find("garbage.obj"), std::string::npos);
  EXPECT_NE(failures.find("truncated.ply"), std::string::npos);
  EXPECT_EQ(std::count(failures.begin(), failures.end(), '\n'), 2);
  EXPECT_NE(r.output.find("garbage.obj"), std::string::npos);  // named on stderr too
  for (const auto& e : fs::directory_iterator(out)) EXPECT_EQ(e.path().string().find(".partial"), std::string::npos);
}

// Three materials naming one missing texture warn once, with the count, on stderr and in
// index.json; another missing texture is its own line.
TEST(RenderBatch, ARepeatedWarningIsOneLineWithItsCount) {
  const fs::path in = tmp_dir("warn-in"), out = tmp_dir("warn-out");
  std::ofstream(in / "m.mtl") << "newmtl a\nmap_Kd gone.png\nnewmtl b\nmap_Kd gone.png\nnewmtl c\nmap_Kd gone.png\n"
                                 "newmtl d\nmap_Kd other.png\n";
  std::ofstream(in / "m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\n"
                                 "usemtl a\nf 1/1 3/1 2/1\nusemtl b\nf 1/1 2/1 4/1\nusemtl c\nf 1/1 4/1 3/1\nusemtl d\nf 2/1 3/1 4/1\n";
  const auto r = run_cli("render --input " + (in / "m.obj").string() + " --out " + out.string() + " --views 0 --res 32 --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto warnings = nlohmann::json::parse(read_file(out / "index.json"))["objects"][0]["warnings"];
  ASSERT_EQ(warnings.size(), 2u) << warnings.dump();
  EXPECT_NE(warnings[0].get<std::string>().find("'gone.png'"), std::string::npos) << warnings.dump();
  EXPECT_NE(warnings[0].get<std::string>().find("(3 times)"), std::string::npos) << warnings.dump();
  EXPECT_NE(warnings[1].get<std::string>().find("'other.png'"), std::string::npos) << warnings.dump();
  EXPECT_EQ(warnings[1].get<std::string>().find("times)"), std::string::npos) << warnings.dump();
  size_t lines = 0;
  for (size_t at = r.output.find("gone.png"); at != std::string::npos; at = r.output.find("gone.png", at + 1)) ++lines;
  EXPECT_EQ(lines, 1u) << r.output;
}

TEST(RenderBatch, OutputsAreIdenticalForOneAndTwoThreads) {
  const fs::path in = tmp_dir("det-in");
  write_png((in / "tex.png").string(), 64, 64, quadrant_texture());
  write_glb(in / "quad.glb", read_file(in / "tex.png"));
  std::ofstream obj(in / "tetra.obj");
  obj << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  obj.close();
  std::map<std::string, std::string> runs[2];
  for (int threads : {1, 2}) {
    const fs::path out = tmp_dir("det-out" + std::to_string(threads));
    const auto r = run_cli("render --input " + in.string() + " --out " + out.string() +
                           " --views 0,18,25 --res 96 --spp 4 --random-elevation --distance-range 1.8,2.4 --seed 5 --quiet --threads " +
                           std::to_string(threads) + " --contact-sheet " + (out / "sheet.png").string());
    ASSERT_EQ(r.code, 0) << r.output;
    runs[threads - 1] = folder_contents(out);
  }
  EXPECT_EQ(runs[0].size(), 2u * (3 * 4) + 4);  // 2 objects x 3 views x 4 files, index, failures, sheet, render's marker
  EXPECT_TRUE(runs[0] == runs[1]);
}

TEST(RenderBatch, ReRendersExactlyTheCamerasOfGivenFiles) {
  const fs::path in = tmp_dir("cams-in"), first = tmp_dir("cams-a"), second = tmp_dir("cams-b");
  std::ofstream(in / "tetra.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  ASSERT_EQ(run_cli("render --input " + (in / "tetra.obj").string() + " --out " + first.string() +
                    " --views 3,30 --res 64 --random-elevation --seed 9 --quiet").code, 0);
  const fs::path a = first / "tetra.obj";
  const auto r = run_cli("render --input " + (in / "tetra.obj").string() + " --out " + second.string() + " --res 64 --seed 9 --quiet --cameras " +
                         (a / "00003.json").string() + " " + (a / "00030.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"00003.png", "00030.png", "00003_nd.exr", "00003.json", "00030.json"})
    EXPECT_EQ(read_file(second / "tetra.obj" / f), read_file(a / f)) << f << ": every field kept";
  // A G-Objaverse file has only the SPEC fields: the pose comes from its origin, the view from its name.
  auto spec_only = nlohmann::json::parse(read_file(a / "00030.json"));
  const auto given = spec_only;
  for (const char* k : {"view", "azimuth", "elevation", "distance", "fx", "fy", "cx", "cy", "width", "height"}) spec_only.erase(k);
  const fs::path g = tmp_dir("cams-g"), third = tmp_dir("cams-c");
  std::ofstream(g / "00030.json") << spec_only.dump();
  ASSERT_EQ(run_cli("render --input " + (in / "tetra.obj").string() + " --out " + third.string() + " --res 64 --quiet --cameras " +
                    (g / "00030.json").string()).code, 0);
  const auto written = nlohmann::json::parse(read_file(third / "tetra.obj" / "00030.json"));
  EXPECT_EQ(written["view"], 30);
  for (const char* k : {"azimuth", "elevation", "distance"}) EXPECT_NEAR(written[k].get<double>(), given[k].get<double>(), 1e-9) << k;
}

TEST(RenderBatch, AWriteErrorStopsTheRunAndLeavesNoHalfObject) {
  const fs::path in = tmp_dir("full-in"), out = tmp_dir("full-out");
  std::ofstream(in / "tetra.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  // No file may grow past 1 KB (sh counts 512-byte blocks), as on a full disk.
  const auto [code, output] =
      run_cli("render --quiet --views 0,1 --res 256 --input " + in.string() + " --out " + out.string(), "ulimit -f 2; exec ");
  EXPECT_EQ(code, 1) << output;
  EXPECT_NE(output.find("cannot write"), std::string::npos) << output;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename() != ".edgebench-render") ADD_FAILURE() << "left behind: " << e.path();  // the marker: the folder is render's
}

// Budgets per object (issue 28): more faces than --max-faces is a failure line before any view;
// an object whose views outlast --object-timeout is a failure line and leaves no folder; a
// sheet seen edge-on in some views says so (it rendered empty views without a word).
TEST(RenderBatch, FaceAndTimeBudgetsMakeFailureLinesAndEmptyViewsAWarning) {
  const fs::path in = tmp_dir("budget-in"), out = tmp_dir("budget-out");
  std::ofstream(in / "tetra.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  auto r = run_cli("render --quiet --views 0,1 --res 64 --max-faces 3 --input " + in.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 3) << r.output;  // every input failed
  std::string failures = read_file(out / "failures.jsonl");
  EXPECT_NE(failures.find("too many faces to render (4 > 3, --max-faces)"), std::string::npos) << failures;
  fs::remove_all(out);
  r = run_cli("render --quiet --views 0,1 --res 64 --object-timeout 1e-9 --input " + in.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 3) << r.output;
  failures = read_file(out / "failures.jsonl");
  EXPECT_NE(failures.find("longer than the time budget of 1e-09 s per object"), std::string::npos) << failures;
  EXPECT_FALSE(fs::exists(out / "tetra.obj")) << "no folder for an object that ran out of time";
  EXPECT_FALSE(fs::exists(out / "tetra.obj.partial"));
  const fs::path flat_in = tmp_dir("budget-flat-in"), flat_out = tmp_dir("budget-flat-out");
  std::ofstream(flat_in / "sheet.obj") << "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 1 2 3\nf 1 3 4\n";  // y = 0: edge-on at elevation 0
  r = run_cli("render --views all --res 64 --input " + flat_in.string() + " --out " + flat_out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("views are empty (the object covers no pixel"), std::string::npos) << r.output;
  // index.json lists them: exactly the views whose PNG has no covered pixel.
  const nlohmann::json index = nlohmann::json::parse(read_file(flat_out / "index.json"));
  std::vector<int> listed = index["objects"][0]["empty_views"].get<std::vector<int>>(), found;
  for (int view = 0; view < kViewCount; ++view) {
    char name[16];
    std::snprintf(name, sizeof name, "%05d.png", view);
    auto png = OIIO::ImageInput::open((flat_out / "sheet.obj" / name).string());
    ASSERT_TRUE(png);
    std::vector<uint8_t> rgba(size_t(64) * 64 * 4);
    ASSERT_TRUE(png->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, rgba.data()));
    bool covered = false;
    for (size_t p = 3; p < rgba.size(); p += 4) covered |= rgba[p] > 0;
    if (!covered) found.push_back(view);
  }
  std::sort(listed.begin(), listed.end());
  EXPECT_FALSE(found.empty());
  EXPECT_EQ(listed, found);
}

// The ownership rule (issue 28): render writes into an empty folder or its own output; a prep
// output or a folder of unrelated files is refused with what is there, and left as it was.
TEST(RenderBatch, RefusesAFolderThatIsNotARenderOutput) {
  const fs::path in = tmp_dir("own-in"), prep = tmp_dir("own-prep"), other = tmp_dir("own-other"), mine = tmp_dir("own-mine");
  std::ofstream(in / "tetra.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  ASSERT_EQ(run_cli("prep --quiet --points 16 --input " + in.string() + " --out " + prep.string()).code, 0);
  const std::string index = read_file(prep / "index.json"), failures = read_file(prep / "failures.jsonl");
  auto r = run_cli("render --quiet --views 0 --res 32 --input " + in.string() + " --out " + prep.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("not empty and not a render output"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("it holds a prep run"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(prep / "index.json"), index);
  EXPECT_EQ(read_file(prep / "failures.jsonl"), failures);
  EXPECT_EQ(run_cli("verify " + prep.string()).code, 0);
  std::ofstream(other / "notes.txt") << "mine\n";
  r = run_cli("render --quiet --views 0 --res 32 --input " + in.string() + " --out " + other.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("(notes.txt)"), std::string::npos) << r.output;
  for (int run = 0; run < 2; ++run) {  // its own output, again and again
    r = run_cli("render --quiet --views 0 --res 32 --input " + in.string() + " --out " + mine.string());
    EXPECT_EQ(r.code, 0) << r.output;
  }
  fs::remove(mine / ".edgebench-render");  // a render of an earlier version: no marker, its index.json
  EXPECT_EQ(run_cli("render --quiet --views 0 --res 32 --resume --input " + in.string() + " --out " + mine.string()).code, 0);
}

// The development corpus's OBJ files under `bytes`, sorted: small real meshes for batch tests.
std::vector<std::string> corpus_objs_below(uintmax_t bytes) {
  std::vector<std::string> meshes;
  for (const auto& e : fs::recursive_directory_iterator(EDGEBENCH_CORPUS))
    if (e.is_regular_file() && e.path().extension() == ".obj" && e.file_size() < bytes) meshes.push_back(e.path().string());
  std::sort(meshes.begin(), meshes.end());
  return meshes;
}

// EdgeRunner's core/provider_dit.py reads G-Objaverse as: tar = GOBJ/<gobj_uid>.tar, member
// <gobj_uid's last part>/campos_512_v4/{vid:05d}/{vid:05d}.png, mask = alpha > 0.5. Read so, the
// mask must hold the object: >= 99% of the mesh's vertices, projected with the view's camera
// JSON from the same tar, fall inside it.
TEST(RenderBatch, TheGobjaverseTarLayoutIsWhatEdgeRunnersLoaderReads) {
  const std::vector<std::string> meshes = corpus_objs_below(80'000);
  ASSERT_GE(meshes.size(), 15u);
  const fs::path dir = tmp_dir("gobjaverse");
  const std::vector<std::string> uids = {"0/10005", "7/4321.glb", "not a/gobjaverse/uid"};
  std::ofstream manifest(dir / "list.txt");
  for (size_t i = 0; i < uids.size(); ++i) manifest << meshes[i * 7] << "\t" << uids[i] << "\n";
  manifest.close();
  const auto r = testing::run_cli("render --quiet --input " + (dir / "list.txt").string() + " --out " + (dir / "out").string() +
                                  " --layout gobjaverse --tar --views front");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<std::string> gobj_uids = {"0/10005", "7/4321", gobjaverse_object_path(uids[2])};
  EXPECT_EQ(gobj_uids[2].find('/'), std::string::npos);  // not two safe parts: one hashed name
  const nlohmann::json index = nlohmann::json::parse(read_file(dir / "out" / "index.json"));
  ASSERT_EQ(index["objects"].size(), 3u);
  for (size_t i = 0; i < uids.size(); ++i) {
    const std::string& gobj_uid = gobj_uids[i];
    EXPECT_EQ(index["objects"][i]["tar"], gobj_uid + ".tar");
    const std::string last = gobj_uid.substr(gobj_uid.find('/') + 1);
    std::map<std::string, std::string> members;
    for (ShardMember& m : read_shard((dir / "out" / (gobj_uid + ".tar")).string())) members[m.name] = std::move(m.data);
    EXPECT_FALSE(fs::exists(dir / "out" / gobj_uid)) << "a tar, not a folder";
    const Mesh mesh = to_render_frame(load_mesh(meshes[i * 7]));
    for (int vid : parse_views("front")) {
      char view[8];
      std::snprintf(view, sizeof view, "%05d", vid);
      const std::string base = last + "/campos_512_v4/" + view + "/" + view;
      for (const char* suffix : {".png", ".json", "_albedo.png", "_nd.exr"}) ASSERT_TRUE(members.count(base + suffix)) << base + suffix;
      const fs::path png = dir / "view.png";
      std::ofstream(png, std::ios::binary) << members[base + ".png"];
      auto in = OIIO::ImageInput::open(png.string());
      ASSERT_TRUE(in);
      ASSERT_EQ(in->spec().width, 512);
      ASSERT_EQ(in->spec().nchannels, 4);  // read IMREAD_UNCHANGED: RGBA
      std::vector<uint8_t> rgba(size_t(512) * 512 * 4);
      ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, rgba.data()));
      const Camera cam = camera_from_json(members[base + ".json"], 512);
      size_t inside = 0;
      for (size_t v = 0; v < mesh.vertex_count(); ++v) {
        double p[3], q[3] = {0, 0, 0};
        for (int k = 0; k < 3; ++k) p[k] = mesh.positions[3 * v + k] - cam.origin[k];
        for (int k = 0; k < 3; ++k) q[0] += p[k] * cam.x[k], q[1] += p[k] * cam.y[k], q[2] += p[k] * cam.z[k];
        const int u = int(std::floor(cam.fx * q[0] / q[2] + cam.cx)), w = int(std::floor(cam.fy * q[1] / q[2] + cam.cy));
        bool masked = false;  // alpha / 255 > 0.5 at the pixel or a neighbour (a vertex on the silhouette's edge)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if (u + dx >= 0 && u + dx < 512 && w + dy >= 0 && w + dy < 512) masked |= rgba[4 * (size_t(w + dy) * 512 + u + dx) + 3] > 127;
        inside += masked;
      }
      EXPECT_GE(double(inside), 0.99 * double(mesh.vertex_count())) << gobj_uid << " view " << vid;
    }
  }
}

// --fill F: the object's bounding sphere spans F of the frame. A sphere's silhouette is that
// sphere: its width in pixels is F x the image width, on every view, and nothing is cropped.
TEST(RenderBatch, FillFramesTheBoundingSphereAtTheGivenShare) {
  const fs::path dir = tmp_dir("fill");
  write_obj((dir / "ball.obj").string(), testing::uv_sphere(0.3f, 96, 96));
  for (const double fill : {0.5, 0.9}) {
    const fs::path out = dir / ("out" + std::to_string(int(fill * 10)));
    const auto r = testing::run_cli("render --quiet --input " + (dir / "ball.obj").string() + " --out " + out.string() +
                                    " --res 256 --views 0,12,30,36 --fill " + std::to_string(fill));
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json index = nlohmann::json::parse(read_file(out / "index.json"));
    EXPECT_EQ(index["objects"][0]["empty_views"], nlohmann::json::array());
    EXPECT_EQ(index["objects"][0]["cropped_views"], 0);
    for (const char* view : {"00000", "00012", "00030", "00036"}) {
      auto in = OIIO::ImageInput::open((out / "ball.obj" / (std::string(view) + ".png")).string());
      ASSERT_TRUE(in);
      std::vector<uint8_t> rgba(size_t(256) * 256 * 4);
      ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, rgba.data()));
      double across = 0;  // the widest row's coverage, in pixels
      for (int y = 0; y < 256; ++y) {
        double row = 0;
        for (int x = 0; x < 256; ++x) row += rgba[4 * (size_t(y) * 256 + x) + 3] / 255.0;
        across = std::max(across, row);
      }
      EXPECT_NEAR(across, fill * 256, 2.0) << "fill " << fill << " view " << view;
    }
  }
  EXPECT_NE(testing::run_cli("render --quiet --input " + (dir / "ball.obj").string() + " --out " + (dir / "bad").string() + " --fill 1.5").code, 0);
  // A mesh whose vertices are one point has nothing to frame: a failure line, and the run goes on.
  const fs::path mixed = dir / "mixed";
  fs::create_directories(mixed);
  write_obj((mixed / "ball.obj").string(), testing::uv_sphere(0.3f, 12, 12));
  std::ofstream(mixed / "point.obj") << "v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n";
  const auto r = testing::run_cli("render --quiet --input " + mixed.string() + " --out " + (dir / "mixed-out").string() + " --res 64 --views 0 --fill 0.8");
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string failures = read_file(dir / "mixed-out" / "failures.jsonl");
  EXPECT_NE(failures.find("point.obj"), std::string::npos) << failures;
  EXPECT_NE(failures.find("nothing to frame"), std::string::npos) << failures;
  EXPECT_TRUE(fs::exists(dir / "mixed-out" / "ball.obj" / "00000.png"));
}

// A render split in three parts (as a job array runs it) and merged is one run, byte for byte:
// every image, camera, tar, index.json and failures.jsonl; a uid listed in two parts and an
// unreadable file end as the failure lines one run writes, in input order.
// --style gobjaverse: each convention in the files, against a render with the default
// conventions and the same lights and framing (so every difference is the convention's).
TEST(RenderBatch, TheGobjaverseStyleWritesEachOfItsConventions) {
  const fs::path dir = tmp_dir("style");
  write_obj((dir / "ball.obj").string(), testing::uv_sphere(0.3f, 24, 24));
  write_obj((dir / "cube.obj").string(), cube(0.4f));
  const std::string common = "render --quiet --input " + dir.string() + " --res 96 --views 0,5,12,27,30,33";
  const auto styled = testing::run_cli(common + " --out " + (dir / "styled").string() + " --style gobjaverse");
  ASSERT_EQ(styled.code, 0) << styled.output;
  const auto plain = testing::run_cli(common + " --out " + (dir / "plain").string() +
                                      " --layout gobjaverse --shading studio --fill 0.8 --elevation object");
  ASSERT_EQ(plain.code, 0) << plain.output;
  const nlohmann::json options = nlohmann::json::parse(read_file(dir / "styled" / "index.json"))["options"];
  EXPECT_EQ(options["layout"], "gobjaverse");
  EXPECT_EQ(options["shading"], "studio");
  EXPECT_EQ(options["fill"], 0.8);
  EXPECT_EQ(options["elevation"], "object");
  EXPECT_EQ(options["exr_half"], true);
  EXPECT_EQ(options["alpha"], "premultiplied");
  EXPECT_EQ(options["albedo_alpha"], "opaque");
  EXPECT_EQ(options["background_normal"], nlohmann::json::array({0.0, 0.0, 1.0}));
  auto read_rgba = [](const fs::path& path) {  // the stored bytes (OpenImageIO would premultiply on reading)
    const std::string bytes = read_file(path);
    std::vector<uint8_t> rgba;
    int w = 0, h = 0;
    std::string error;
    EXPECT_TRUE(decode_png(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), rgba, w, h, error)) << path << ": " << error;
    rgba.resize(size_t(96) * 96 * 4);
    return rgba;
  };
  std::map<std::string, std::vector<double>> elevations;
  for (const char* object : {"ball", "cube"})
    for (const char* view : {"00000", "00005", "00012", "00027", "00030", "00033"}) {
      const fs::path sv = dir / "styled" / object / "campos_96_v4" / view, pv = dir / "plain" / object / "campos_96_v4" / view;
      const auto colour = read_rgba(sv / (std::string(view) + ".png")), straight = read_rgba(pv / (std::string(view) + ".png"));
      const auto albedo = read_rgba(sv / (std::string(view) + "_albedo.png")), albedo_straight = read_rgba(pv / (std::string(view) + "_albedo.png"));
      size_t partial = 0;
      for (size_t i = 0; i < colour.size(); i += 4) {
        const unsigned a = straight[i + 3];
        partial += a > 0 && a < 255;
        ASSERT_EQ(colour[i + 3], a);
        EXPECT_EQ(albedo[i + 3], 255);
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(colour[i + size_t(k)], (straight[i + size_t(k)] * a + 127) / 255) << object << " " << view;
          ASSERT_EQ(albedo[i + size_t(k)], (albedo_straight[i + size_t(k)] * albedo_straight[i + 3] + 127) / 255);
        }
      }
      EXPECT_GT(partial, 0u) << "edge pixels, where premultiplying changes the colour";
      auto in = OIIO::ImageInput::open((sv / (std::string(view) + "_nd.exr")).string());
      ASSERT_TRUE(in);
      EXPECT_EQ(in->spec().format, OIIO::TypeDesc::HALF);
      std::vector<float> nd(size_t(96) * 96 * 4);
      ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, nd.data()));
      size_t background = 0;
      for (size_t i = 0; i < nd.size(); i += 4)
        if (nd[i + 3] == 0) {
          ++background;
          ASSERT_EQ(nd[i], 0.0f);
          ASSERT_EQ(nd[i + 1], 0.0f);
          ASSERT_EQ(nd[i + 2], 1.0f);
        }
      EXPECT_GT(background, 1000u);
      const nlohmann::json camera = nlohmann::json::parse(read_file(sv / (std::string(view) + ".json")));
      elevations[std::string(object) + (std::atoi(view) < 24 ? "A" : "B")].push_back(camera["elevation"].get<double>());
    }
  for (const auto& [ring, values] : elevations) {
    for (double e : values) EXPECT_EQ(e, values.front()) << ring << ": one elevation per object and ring";
    const double low = ring.back() == 'A' ? 5 : -5, high = ring.back() == 'A' ? 30 : 5;
    EXPECT_TRUE(values.front() >= low && values.front() <= high) << ring << " " << values.front();
  }
  EXPECT_NE(elevations["ballA"].front(), elevations["cubeA"].front()) << "drawn per object";
  // The export composites either kind of alpha to the same opaque images.
  const auto a = testing::run_cli("render --export-images " + (dir / "styled").string() + " --out " + (dir / "export-styled").string());
  const auto b = testing::run_cli("render --export-images " + (dir / "plain").string() + " --out " + (dir / "export-plain").string());
  ASSERT_EQ(a.code, 0) << a.output;
  ASSERT_EQ(b.code, 0) << b.output;
  const auto styled_export = testing::folder_contents(dir / "export-styled"), plain_export = testing::folder_contents(dir / "export-plain");
  ASSERT_EQ(styled_export.size(), plain_export.size());
  for (const auto& [name, bytes] : plain_export) {
    const auto x = read_rgba(dir / "export-styled" / name), y = read_rgba(dir / "export-plain" / name);
    for (size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(int(x[i]), int(y[i]), 1) << name;
  }
  EXPECT_EQ(testing::run_cli(common + " --out " + (dir / "bad").string() + " --random-elevation --elevation object").code, 2);
}

TEST(RenderBatch, AThreePartSplitMergedEqualsOneRunByteForByte) {
  const std::vector<std::string> meshes = corpus_objs_below(40'000);
  ASSERT_GE(meshes.size(), 30u);
  const fs::path dir = tmp_dir("split");
  std::ofstream(dir / "broken.obj") << "v 0 0 0\nf 1 2 3\n";
  std::ofstream list(dir / "list.txt");
  for (size_t i = 0; i < 10; ++i) list << meshes[i * 3] << "\t" << (i == 2 || i == 9 ? "0/dup" : std::to_string(i) + "/" + std::to_string(100 + i)) << "\n";
  list << (dir / "broken.obj").string() << "\t9/broken\n";
  list.close();
  for (const std::string layout : {"--layout edgebench", "--layout gobjaverse --tar"}) {
    const std::string args = "render --quiet --views 0,12,36 --res 64 --input " + (dir / "list.txt").string() + " " + layout;
    fs::remove_all(dir / "full");
    const auto full = testing::run_cli(args + " --out " + (dir / "full").string());
    ASSERT_EQ(full.code, 0) << full.output;
    std::string parts;
    for (int p = 0; p < 3; ++p) {
      const fs::path part = dir / ("part" + std::to_string(p));
      fs::remove_all(part);
      const auto r = testing::run_cli(args + " --shard-index " + std::to_string(p) + " --num-shards 3 --out " + part.string());
      ASSERT_EQ(r.code, 0) << r.output;
      parts += " " + part.string();
    }
    fs::remove_all(dir / "merged");
    const auto m = testing::run_cli("render --merge" + parts + " --out " + (dir / "merged").string());
    ASSERT_EQ(m.code, 0) << m.output;
    const auto want = testing::folder_contents(dir / "full"), got = testing::folder_contents(dir / "merged");
    EXPECT_EQ(want.size(), got.size()) << layout;
    for (const auto& [name, bytes] : want) {
      ASSERT_TRUE(got.count(name)) << layout << ": " << name;
      EXPECT_TRUE(got.at(name) == bytes) << layout << ": " << name << " differs";
    }
    const std::string failures = read_file(dir / "merged" / "failures.jsonl");
    EXPECT_NE(failures.find("duplicate uid '0/dup'"), std::string::npos) << failures;
    EXPECT_NE(failures.find("9/broken"), std::string::npos) << failures;
  }
  // Parts out of order, or missing one, are refused and nothing is written.
  const auto wrong = testing::run_cli("render --merge " + (dir / "part1").string() + " " + (dir / "part0").string() + " " +
                                      (dir / "part2").string() + " --out " + (dir / "wrong").string());
  EXPECT_NE(wrong.code, 0);
  EXPECT_NE(wrong.output.find("give all 3 parts, in order"), std::string::npos) << wrong.output;
  EXPECT_FALSE(fs::exists(dir / "wrong"));
  // A part index without the count is a usage error, as for prep.
  const auto alone = testing::run_cli("render --quiet --input " + (dir / "list.txt").string() + " --out " + (dir / "alone").string() +
                                      " --shard-index 1");
  EXPECT_EQ(alone.code, 2) << alone.output;
  EXPECT_NE(alone.output.find("--shard-index needs --num-shards"), std::string::npos) << alone.output;
}

TEST(RenderBatch, ObjectFolderNamesStaySafe) {
  EXPECT_EQ(object_folder_name("abc-123_x.glb"), "abc-123_x.glb");
  for (const std::string& uid : std::vector<std::string>{"../up", "a/b", "..", ".", std::string("nul\0x", 5), "x.partial", ""}) {
    const std::string n = object_folder_name(uid);
    EXPECT_EQ(n.find('/'), std::string::npos);
    EXPECT_NE(n[0], '.');
    EXPECT_EQ(n.find('\0'), std::string::npos);
    EXPECT_EQ(n.find(".partial"), std::string::npos);
  }
  EXPECT_NE(object_folder_name("a/b"), object_folder_name("a_b"));
}

}  // namespace
}  // namespace edgebench::render

namespace edgebench::render {
namespace {

size_t border_pixels(const ViewImages& v) {
  size_t n = 0;
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x)
      if ((x == 0 || y == 0 || x == v.width - 1 || y == v.height - 1) && v.color[4 * (size_t(y) * v.width + x) + 3] > 0) ++n;
  return n;
}

size_t uncovered_depth(const ViewImages& v) {  // covered at all, but no depth
  size_t n = 0;
  for (size_t p = 0; p < size_t(v.width) * v.height; ++p) n += v.color[4 * p + 3] > 0 && v.normal_depth[4 * p + 3] == 0;
  return n;
}

size_t depth_without_alpha(const ViewImages& v) {  // a depth where no colour sample covers
  size_t n = 0;
  for (size_t p = 0; p < size_t(v.width) * v.height; ++p) n += v.color[4 * p + 3] == 0 && v.normal_depth[4 * p + 3] != 0;
  return n;
}

// The unit cube is the worst normalized object (its corners lie on the bounding sphere).
TEST(RenderFraming, NoViewOfTheUnitCubeIsCroppedAtTheDefaultDistance) {
  const ObjectScene scene(cube(), nullptr);
  ViewLayoutOptions layout;
  layout.resolution = 128;
  size_t cropped_default = 0, cropped_at_2 = 0;
  for (const Camera& c : make_view_cameras(parse_views("all"), "cube", layout)) cropped_default += border_pixels(scene.render(c, {})) > 0;
  layout.distance_min = layout.distance_max = 2.0;
  for (const Camera& c : make_view_cameras(parse_views("all"), "cube", layout)) cropped_at_2 += border_pixels(scene.render(c, {})) > 0;
  EXPECT_EQ(cropped_default, 0u);
  EXPECT_GT(cropped_at_2, 20u) << "the old default cropped most views of the cube";
}

// Pixel centres on the image diagonals lie exactly on the edges the cube's front faces share,
// and silhouette pixels are covered by some samples but not by their centre: every covered
// pixel still has a depth (the normal + depth EXR agrees with alpha).
TEST(RenderRobust, EveryCoveredPixelOfTheCubeHasADepth) {
  const ObjectScene scene(cube(), nullptr);
  size_t holes = 0, covered = 0;
  for (double d : {2.0, 2.6, 3.0}) {
    const ViewImages v = scene.render(camera_at(0, -d, 0), {});
    holes += uncovered_depth(v);
    covered += size_t(coverage(v));
  }
  ViewLayoutOptions layout;
  for (const Camera& c : make_view_cameras(parse_views("all"), "cube", layout)) holes += uncovered_depth(scene.render(c, {}));
  EXPECT_GT(covered, 100000u);
  EXPECT_EQ(holes, 0u);
}

// A mesh without a material renders in the documented grey (0.8 linear, 231 in sRGB) whatever
// its format, not in the colour each importer makes up (OBJ 0.6, STL and PLY 1.0).
TEST(RenderMaterial, OneGreyForEveryFormatWithoutAMaterial) {
  const fs::path dir = tmp_dir("no-material");
  std::ofstream(dir / "m.obj") << "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n";
  for (const char* ext : {"stl", "ply", "glb"}) {
    const std::string cmd = "assimp export '" + (dir / "m.obj").string() + "' '" + (dir / "m.").string() + ext + "'" +
                            (std::string(ext) == "glb" ? " -fglb2" : "") + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  std::map<std::string, int> centre;
  for (const char* ext : {"obj", "stl", "ply", "glb"}) {
    const fs::path out = dir / (std::string("out-") + ext);
    const auto r = run_cli("render --quiet --views 18 --res 32 --input " + (dir / "m.").string() + ext + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    auto in = OIIO::ImageInput::open((out / (std::string("m.") + ext) / "00018_albedo.png").string());
    ASSERT_TRUE(in) << ext;
    std::vector<uint8_t> px(32 * 32 * 4);
    ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, px.data()));
    const size_t mid = 4 * (16 * 32 + 16);
    ASSERT_GT(px[mid + 3], 0) << ext << ": the quad covers the centre";
    centre[ext] = px[mid];
    EXPECT_EQ(px[mid], px[mid + 1]) << ext << ": grey";
  }
  for (const auto& [ext, value] : centre) EXPECT_NEAR(value, 231, 1) << ext;
}

}  // namespace
}  // namespace edgebench::render
namespace edgebench::render {
namespace {

// The RenderCorpus tests load in helpers: some files of other corpora crash assimp.
IsolationOptions corpus_isolation() {
  IsolationOptions isolation;
  isolation.worker_command = {(fs::path(EDGEBENCH_CLI).parent_path() / "edgebench-load-worker").string()};
  return isolation;
}

// Every mesh of the development corpus, all 40 views at the defaults (at 128 px): no view
// cropped, no covered pixel without a depth, and no depth where alpha is 0.
// EDGEBENCH_RENDER_CORPUS=DIR runs the same checks on another corpus (docs/CORPUS2.md).
TEST(RenderCorpus, NoViewIsCroppedAndEveryCoveredPixelHasADepth) {
  const char* other = std::getenv("EDGEBENCH_RENDER_CORPUS");
  const auto files = list_mesh_files(other ? other : EDGEBENCH_CORPUS);
  ASSERT_GT(files.size(), other ? 0u : 500u);
  size_t objects = 0, cropped = 0, holes = 0, covered = 0, textured = 0, texture_warnings = 0, stray_depths = 0;
  ViewLayoutOptions layout;
  layout.resolution = 128;
  const MeshLoader loader(corpus_isolation());
  for (const std::string& file : files) {
    Mesh m;
    try {
      m = to_render_frame(loader.load(file));
    } catch (const MeshError&) {
      continue;  // the few files assimp cannot read
    }
    textured += std::any_of(m.materials.begin(), m.materials.end(), [](const Material& x) { return !x.base_color_texture.empty(); });
    std::vector<std::string> warnings;
    const ObjectScene scene(std::move(m), &warnings);
    ++objects;
    texture_warnings += warnings.size();
    for (const Camera& c : make_view_cameras(parse_views("all"), file, layout)) {
      const ViewImages v = scene.render(c, {});
      cropped += border_pixels(v) > 0;
      holes += uncovered_depth(v);
      stray_depths += depth_without_alpha(v);
      covered += size_t(coverage(v));
    }
  }
  std::printf("%zu objects, %zu with a texture, %zu texture warnings, %zu cropped views, %zu covered pixels without depth, "
              "%zu depths without alpha\n", objects, textured, texture_warnings, cropped, holes, stray_depths);
  EXPECT_GT(objects, other ? 0u : 550u);
  EXPECT_GT(covered, objects * 40 * 1000) << "the objects fill the views";
  EXPECT_EQ(cropped, 0u) << "views cropped";
  EXPECT_EQ(holes, 0u) << "covered pixels without a depth";
  EXPECT_EQ(stray_depths, 0u) << "depths where alpha is 0: masks from the PNG and the EXR would differ";
}

// The rasterized visibility (raster_visibility.h) against Embree's rays on every mesh of the
// development corpus (or EDGEBENCH_RENDER_CORPUS), four views each at 128 px, 4 and 16 spp:
// the same pixels covered, the same colours (within 8-bit rounding) and the same depths,
// except where a sample falls within rounding of an edge (one sample of a silhouette pixel, a
// sliver's face) or two faces lie at one depth. Coplanar overlapping faces of different colours
// (z-fighting: three cubes sharing a side plane in the assimp test models, an IFC building)
// show either face by rounding in Embree and the first by index when rasterized: an object
// whose colours differ on more than 1/2000 of its pixels is counted, and at most 1% may.
TEST(RenderCorpus, RasterizedViewsEqualTracedViews) {
  const char* other = std::getenv("EDGEBENCH_RENDER_CORPUS");
  const auto files = list_mesh_files(other ? other : EDGEBENCH_CORPUS);
  ViewLayoutOptions layout;
  layout.resolution = 128;
  const MeshLoader loader(corpus_isolation());
  size_t objects = 0, covered = 0, alpha_differs = 0, color_differs = 0, depth_differs = 0, depths = 0;
  size_t depth_apart = 0;  // another face's depth
  std::vector<std::string> colour_outliers;
  for (const std::string& file : files) {
    Mesh m;
    try {
      m = to_render_frame(loader.load(file));
    } catch (const MeshError&) {
      continue;
    }
    const ObjectScene scene(std::move(m), nullptr);
    ++objects;
    size_t object_covered = 0, object_colour = 0;
    for (const Camera& c : make_view_cameras(parse_views("0,7,21,30"), file, layout))
      for (int spp : {4, 16}) {
        const ViewImages r = scene.render(c, {spp, false, 0, false}), t = scene.render(c, {spp, false, 0, true});
        for (size_t p = 0; p < size_t(c.width) * c.height; ++p) {
          object_covered += t.color[4 * p + 3] > 0;
          alpha_differs += r.color[4 * p + 3] != t.color[4 * p + 3];
          bool differs = false;
          for (int k = 0; k < 3; ++k) differs |= std::abs(int(r.color[4 * p + k]) - int(t.color[4 * p + k])) > 1;
          object_colour += differs;
          const float a = r.normal_depth[4 * p + 3], b = t.normal_depth[4 * p + 3];
          if (a > 0 && b > 0) {
            ++depths;
            const double rel = std::abs(double(a) - double(b)) / double(b);
            depth_differs += rel > 1e-6, depth_apart += rel > 1e-5;
          }
        }
      }
    covered += object_covered, color_differs += object_colour;
    if (object_colour > std::max<size_t>(20, object_covered / 2000)) colour_outliers.push_back(file);
  }
  std::printf("%zu objects, %zu covered pixels: alpha differs at %zu, colour at %zu (%zu objects beyond 1/2000 of theirs); of %zu "
              "depths %zu differ by more than 1e-6 (relative), %zu by more than 1e-5\n", objects, covered, alpha_differs, color_differs,
              colour_outliers.size(), depths, depth_differs, depth_apart);
  for (const std::string& f : colour_outliers) std::printf("  colours differ: %s\n", f.c_str());
  EXPECT_GT(objects, other ? 0u : 550u);
  EXPECT_LT(alpha_differs, covered / 20000);
  EXPECT_LE(colour_outliers.size(), objects / 100);
  EXPECT_LT(depth_differs, depths / 2000) << "Embree's float depth is a few ulps off; the rasterized one is the plane's, rounded once";
  EXPECT_LT(depth_apart, depths / 20000);
}

}  // namespace
}  // namespace edgebench::render

// --- image decoding and files (issue 18: no OpenImageIO at start-up) --------------------
namespace edgebench::render {
namespace {

namespace OIIO = OIIO_NAMESPACE;

void write_with_oiio(const fs::path& path, int w, int h, const std::vector<uint8_t>& rgba, int channels = 4) {
  std::vector<uint8_t> px;
  for (size_t i = 0; i < rgba.size(); i += 4) px.insert(px.end(), rgba.begin() + long(i), rgba.begin() + long(i) + channels);
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out) << path;
  OIIO::ImageSpec spec(w, h, channels, OIIO::TypeDesc::UINT8);
  spec.attribute("CompressionQuality", 100);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // the texels as given, not divided by alpha
  ASSERT_TRUE(out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, px.data()) && out->close()) << path;
}

// PNG and JPEG decode in process, TGA and BMP through the OpenImageIO module: every format
// gives the texture's four quadrants.
TEST(RenderTexture, EveryImageFormatGivesTheSameTexture) {
  const fs::path dir = tmp_dir("formats");
  for (const char* ext : {"png", "jpg", "tga", "bmp"}) {
    const fs::path sub = dir / ext;
    fs::create_directories(sub);
    write_with_oiio(sub / (std::string("tex.") + ext), 64, 64, quadrant_texture(), std::string(ext) == "jpg" ? 3 : 4);
    write_gltf(sub / "quad.gltf", std::string("tex.") + ext);
    std::vector<std::string> warnings;
    const ObjectScene scene(to_render_frame(load_mesh((sub / "quad.gltf").string())), &warnings);
    EXPECT_TRUE(warnings.empty()) << ext << ": " << (warnings.empty() ? "" : warnings.front());
    SCOPED_TRACE(ext);
    expect_quadrants(scene.render(quad_camera(), {}));
  }
}

// Our decoders and bilinear sampler give what OpenImageIO's reader and TextureSystem gave
// (bilinear, periodic, no mip-maps, straight alpha), then sRGB to linear: on random texels of an odd-sized
// texture, at random coordinates far outside [0, 1] too.
TEST(RenderTexture, SamplerEqualsOpenImageIOsBilinearLookup) {
  const fs::path dir = tmp_dir("sampler");
  const int w = 37, h = 23;
  std::vector<uint8_t> rgba(size_t(w) * h * 4);
  uint64_t state = 20261215;
  for (uint8_t& b : rgba) b = uint8_t((state = state * 6364136223846793005ull + 1442695040888963407ull) >> 56);
  write_with_oiio(dir / "tex.png", w, h, rgba);
  const std::string bytes = read_file(dir / "tex.png");
  DecodedImage decoded;
  std::string error;
  ASSERT_TRUE(decode_image(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), "png", decoded, error)) << error;
  ASSERT_EQ(decoded.width, w);
  EXPECT_EQ(decoded.rgba, rgba);

  Mesh mesh;
  mesh.materials.resize(1);
  mesh.materials[0].base_color_texture = "tex.png";
  mesh.materials[0].texture_file = (dir / "tex.png").string();
  const TextureSet set(mesh, nullptr);
  ASSERT_TRUE(set.has_texture(0));
  OIIO::TextureSystem* ts = OIIO::TextureSystem::create(true);  // shared, never destroyed: OpenImageIO 2.4's destroy() trips ASan
  ts->attribute("unassociatedalpha", 1);  // straight colour, as Cycles reads a PNG (not premultiplied)
  OIIO::TextureOpt opt;
  opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
  opt.interpmode = OIIO::TextureOpt::InterpBilinear;
  opt.mipmode = OIIO::TextureOpt::MipModeNoMIP;
  const OIIO::ustring name((dir / "tex.png").string());
  double worst = 0;
  for (int i = 0; i < 5000; ++i) {
    const float u = float(int((state = state * 6364136223846793005ull + 1) >> 40) % 60000) / 10000.0f - 3;
    const float v = float(int((state = state * 6364136223846793005ull + 1) >> 40) % 60000) / 10000.0f - 3;
    float ours[4], theirs[4];
    set.lookup(0, u, v, ours);
    ASSERT_TRUE(ts->texture(name, opt, u, 1 - v, 0, 0, 0, 0, 4, theirs));
    for (int c = 0; c < 3; ++c) {
      const double s = theirs[c], linear = s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
      worst = std::max(worst, std::abs(linear - ours[c]));
    }
    worst = std::max(worst, double(std::abs(theirs[3] - ours[3])));
  }
  EXPECT_LT(worst, 2e-5);
}

// A texture no decoder reads, or the module missing: a warning that says so, the base colour.
TEST(RenderTexture, UnreadableFormatsAndAMissingModuleAreWarnings) {
  const fs::path dir = tmp_dir("unreadable");
  std::ofstream(dir / "tex.xyz") << "not an image";
  write_gltf(dir / "quad.gltf", "tex.xyz");
  std::vector<std::string> warnings;
  const ObjectScene scene(to_render_frame(load_mesh((dir / "quad.gltf").string())), &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("texture 'tex.xyz' cannot be read"), std::string::npos) << warnings[0];

  write_with_oiio(dir / "tex.tga", 64, 64, quadrant_texture());
  write_gltf(dir / "quad.gltf", "tex.tga");
  const auto r = run_cli("render --quiet --views 0 --res 16 --input " + (dir / "quad.gltf").string() + " --out " + (dir / "out").string(),
                         "EDGEBENCH_IMAGE_MODULE=/nonexistent/module.so ");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("EDGEBENCH_IMAGE_MODULE"), std::string::npos) << r.output;
}

// --exr-half: the normal + depth EXR in float16, the same values to float16's precision.
TEST(RenderFiles, ExrHalfHoldsTheSameNormalsAndDepths) {
  const fs::path dir = tmp_dir("exr-half");
  std::ofstream(dir / "m.obj") << "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n";
  for (const char* mode : {"full", "half"}) {
    const auto r = run_cli(std::string("render --quiet --views 18 --res 40 --input ") + (dir / "m.obj").string() + " --out " +
                           (dir / mode).string() + (std::string(mode) == "half" ? " --exr-half" : ""));
    ASSERT_EQ(r.code, 0) << r.output;
  }
  std::vector<float> px[2];
  for (int k = 0; k < 2; ++k) {
    auto in = OIIO::ImageInput::open((dir / (k ? "half" : "full") / "m.obj" / "00018_nd.exr").string());
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().format, k ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(in->spec().nchannels, 4);
    px[k].resize(40 * 40 * 4);  // 40: the last 16-row chunk is partial
    ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px[k].data()));
  }
  size_t covered = 0;
  for (size_t i = 0; i < px[0].size(); ++i) {
    EXPECT_NEAR(px[1][i], px[0][i], 1e-3 * std::max(1.0f, std::abs(px[0][i])));
    covered += i % 4 == 3 && px[0][i] > 0;
  }
  EXPECT_GT(covered, 100u);
}


// One file, one object folder: given alone, or in a manifest by its absolute path, it is
// OUT/x.obj (its uid is its file name, as in prep); a relative manifest path is its own uid.
TEST(RenderNaming, AFileHasOneFolderNameHoweverItIsListed) {
  const fs::path dir = tmp_dir("naming");
  fs::create_directories(dir / "in" / "sub");
  std::ofstream(dir / "in" / "sub" / "x.obj") << "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nf 1 2 3\n";
  std::ofstream(dir / "in" / "abs.txt") << (dir / "in" / "sub" / "x.obj").string() << "\n";
  std::ofstream(dir / "in" / "rel.txt") << "sub/x.obj\n";
  const std::pair<const char*, const char*> cases[] = {{"sub/x.obj", "x.obj"}, {"abs.txt", "x.obj"}, {"rel.txt", "sub_x_obj_"}};
  for (const auto& [input, folder] : cases) {
    const fs::path out = dir / (std::string("out-") + input);
    const auto r = run_cli("render --quiet --views 0 --res 16 --input " + (dir / "in" / input).string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const auto index = nlohmann::json::parse(read_file(out / "index.json"));
    ASSERT_EQ(index["objects"].size(), 1u) << input;
    const std::string name = index["objects"][0]["folder"];
    EXPECT_EQ(name.substr(0, std::strlen(folder)), folder) << input;
    EXPECT_TRUE(fs::is_directory(out / name)) << input;
  }
}


// The EXR writer copies the bytes of an all-zero 32 x 32 tile instead of compressing it
// again: what OpenEXR reads back is exactly the image, zero tiles, partial last tiles and all.
TEST(RenderFiles, ExrReadsBackExactlyWithZeroTiles) {
  const fs::path dir = tmp_dir("exr-exact");
  const int w = 70, h = 100;  // two full tile columns and a partial one, three full tile rows and a partial one
  std::vector<float> px(size_t(w) * h * 4, 0.0f);
  uint64_t state = 7;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if ((x / 32 == 1 && y / 32 == 1) || x >= 64 || y >= 96)  // five full tiles stay zero: copies of one cached tile
        for (int c = 0; c < 4; ++c) px[(size_t(y) * w + x) * 4 + c] = float(int((state = state * 6364136223846793005ull + 1) >> 44)) * 1e-3f - 300;
  for (bool half : {false, true}) {
    const fs::path path = dir / (half ? "half.exr" : "full.exr");
    write_exr_file(path.string(), w, h, px.data(), half);
    auto in = OIIO::ImageInput::open(path.string());
    ASSERT_TRUE(in) << OIIO::geterror();
    ASSERT_EQ(in->spec().width, w);
    ASSERT_EQ(in->spec().height, h);
    std::vector<float> back(px.size());
    ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, back.data()));
    for (size_t i = 0; i < px.size(); ++i)
      ASSERT_NEAR(back[i], px[i], half ? 1e-3 * std::max(1.0f, std::abs(px[i])) : 0.0) << (half ? "half" : "float") << " at " << i;
  }
  EXPECT_FALSE(fs::exists(dir / "full.exr.partial.exr"));
}


// Each contact-sheet tile has its object's name below it: ink in the label band of a named
// tile, none under an unnamed one, and the tiles themselves untouched.
TEST(RenderContactSheet, TilesAreLabelledInABandBelow) {
  ViewImages tile;
  tile.width = tile.height = 256;
  tile.color.assign(size_t(256) * 256 * 4, 0);  // transparent: white on the sheet
  int w = 0, h = 0;
  const auto sheet = contact_sheet({&tile, &tile}, {"pawn.obj", ""}, 2, &w, &h);
  ASSERT_EQ(w, 512);
  ASSERT_GT(h, 256);
  auto ink = [&](int x0, int x1, int y0, int y1) {
    size_t n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += sheet[4 * (size_t(y) * w + x)] == 0;
    return n;
  };
  EXPECT_EQ(ink(0, 512, 0, 256), 0u);
  EXPECT_GT(ink(0, 256, 256, h), 100u);  // 8 characters at scale 2
  EXPECT_EQ(ink(256, 512, 256, h), 0u);
  EXPECT_THROW(contact_sheet({&tile}, {}, 1, &w, &h), std::invalid_argument);
}


// A file that cannot be written is an error naming it, and no partial file stays behind.
TEST(RenderFiles, WriteErrorsNameTheFile) {
  const fs::path dir = tmp_dir("write-errors");
  const std::vector<float> nd(16 * 16 * 4, 1.0f);
  const std::vector<uint8_t> rgba(16 * 16 * 4, 7);
  const std::string exr = (dir / "missing" / "a_nd.exr").string(), png = (dir / "missing" / "a.png").string();
  try {
    write_exr_file(exr, 16, 16, nd.data(), false);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(exr), std::string::npos) << e.what();
  }
  try {
    write_png_file(png, 16, 16, rgba.data());
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(png), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

// Our PNG framing (libdeflate underneath) reads back exactly through libspng, which checks
// every chunk's CRC and the zlib stream's checksum, and through OpenImageIO (libpng).
TEST(RenderFiles, PngReadsBackExactly) {
  const fs::path dir = tmp_dir("png-exact");
  const int w = 29, h = 17;
  std::vector<uint8_t> px(size_t(w) * h * 4);
  uint64_t state = 11;
  for (size_t i = 0; i < px.size(); ++i) px[i] = i < px.size() / 3 ? 0 : uint8_t((state = state * 6364136223846793005ull + 1) >> 56);
  write_png_file((dir / "a.png").string(), w, h, px.data());
  const std::string bytes = read_file(dir / "a.png");
  std::vector<uint8_t> back;
  int bw = 0, bh = 0;
  std::string error;
  ASSERT_TRUE(decode_png(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), back, bw, bh, error)) << error;
  EXPECT_EQ(bw, w);
  EXPECT_EQ(bh, h);
  EXPECT_EQ(back, px);
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // the bytes as stored, not premultiplied
  std::vector<uint8_t> oiio(px.size());
  auto in = OIIO::ImageInput::open((dir / "a.png").string(), &config);
  ASSERT_TRUE(in && in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, oiio.data()));
  EXPECT_EQ(oiio, px);
  EXPECT_FALSE(fs::exists(dir / "a.png.partial.png"));
}

// A PNG that is only a valid IHDR (RGBA, 8 bits, `w` x `h`) and IEND: what a decoder reads first.
std::string png_header_only(uint32_t w, uint32_t h) {
  auto be32 = [](uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; };
  auto chunk = [&](const std::string& type, const std::string& data) {
    const std::string body = type + data;
    return be32(uint32_t(data.size())) + body + be32(uint32_t(crc32(0, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()))));
  };
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", be32(w) + be32(h) + std::string("\x08\x06\x00\x00\x00", 5)) + chunk("IEND", "");
}

// The pixel budget (issue 28): 16384 x 16384 is within the side limit but over 8192^2 pixels per
// texture, and a real image over what is left of an object's budget is refused too, from its
// header (PNG, JPEG, WebP) before decoding. Three such textures rendered in 139 s and 3.16 GB.
TEST(RenderTexture, TexturesBeyondThePixelBudgetAreRefusedFromTheirHeader) {
  const std::string big = png_header_only(16384, 16384);
  DecodedImage image;
  std::string error;
  EXPECT_FALSE(decode_image(reinterpret_cast<const uint8_t*>(big.data()), big.size(), "png", image, error));
  EXPECT_NE(error.find("16384 x 16384 pixels, more than the 67108864 left of the texture budget"), std::string::npos) << error;
  const fs::path dir = tmp_dir("budget-textures");
  const int w = 64, h = 48;
  write_with_oiio(dir / "small.png", w, h, std::vector<uint8_t>(size_t(w) * h * 4, 200));
  const std::string small = read_file(dir / "small.png");
  error.clear();
  EXPECT_TRUE(decode_image(reinterpret_cast<const uint8_t*>(small.data()), small.size(), "png", image, error, w * h)) << error;
  EXPECT_FALSE(decode_image(reinterpret_cast<const uint8_t*>(small.data()), small.size(), "png", image, error, w * h - 1));
  EXPECT_NE(error.find("64 x 48 pixels, more than the 3071 left"), std::string::npos) << error;
  // Behind a quad, in a 2 GB address space: the view renders with the base colour and says why.
  std::ofstream(dir / "tex.png", std::ios::binary) << big;
  write_gltf(dir / "quad.gltf", "tex.png");
  const fs::path out = tmp_dir("budget-textures-out");
#if !defined(__SANITIZE_ADDRESS__)
  const auto r = run_cli("render --views 0 --res 32 --input " + (dir / "quad.gltf").string() + " --out " + out.string(), "prlimit --as=2000000000 ");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("left of the texture budget"), std::string::npos) << r.output;
#endif
}

// A texture whose header claims 20000 x 20000 pixels (1.6 GB decoded) is refused before any
// pixel is allocated: a warning, the base colour.
TEST(RenderTexture, AHugeDeclaredTextureIsRefused) {
  const fs::path dir = tmp_dir("huge");
  const std::string png = png_header_only(20000, 20000);
  std::ofstream(dir / "tex.png", std::ios::binary) << png;
  write_gltf(dir / "quad.gltf", "tex.png");
  std::vector<std::string> warnings;
  const ObjectScene scene(to_render_frame(load_mesh((dir / "quad.gltf").string())), &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("texture 'tex.png' cannot be read"), std::string::npos) << warnings[0];
}


// Two coincident squares of two colours, one facing the camera and one facing away (so they
// fall on both sides of the rasterizer's split of a tile's faces): at equal depth the first
// face in the file is seen, whichever side it shows, over the whole square.
TEST(RenderRaster, EqualDepthsShowTheFirstFace) {
  for (bool red_first : {true, false}) {
    Mesh m;
    m.positions = {-0.3f, 0, -0.3f, 0.3f, 0, -0.3f, 0.3f, 0, 0.3f, -0.3f, 0, 0.3f};
    const std::vector<uint32_t> facing = {0, 1, 2, 0, 2, 3}, away = {0, 2, 1, 0, 3, 2};
    m.faces = facing, m.faces.insert(m.faces.end(), away.begin(), away.end());
    m.materials.resize(2);
    m.materials[0].base_color[0] = 1, m.materials[0].base_color[1] = m.materials[0].base_color[2] = 0;  // red
    m.materials[1].base_color[1] = 1, m.materials[1].base_color[0] = m.materials[1].base_color[2] = 0;  // green
    m.face_material = red_first ? std::vector<uint32_t>{0, 0, 1, 1} : std::vector<uint32_t>{1, 1, 0, 0};
    const ObjectScene scene(std::move(m), nullptr);
    const ViewImages v = scene.render(camera_at(0, -2.6, 0, 64), {4, false, 0});
    size_t red = 0, green = 0;
    for (size_t p = 0; p < size_t(v.width) * v.height; ++p) {
      if (v.albedo[4 * p + 3] == 0) continue;
      red += v.albedo[4 * p] > 0 && v.albedo[4 * p + 1] == 0;
      green += v.albedo[4 * p + 1] > 0 && v.albedo[4 * p] == 0;
    }
    EXPECT_GT(red + green, 400u) << "the square covers the middle of the view";
    EXPECT_EQ(red_first ? green : red, 0u) << (red_first ? "red" : "green") << " is first in the file";
  }
}

// Ray packets whose pixels no triangle's projection reaches are not traced (Embree's rays here,
// trace_only). The same objects with a triangle behind the camera (which turns the skipping
// off: its projection is unbounded, and it widens the traced area to the whole image) give the
// same images, byte for byte: the
// skipped rays would all have missed, and the traced packets are the same. A sphere and two
// far-apart slivers leave most pixels of the object's box empty; the sample counts give
// packets of 16, 5, 4 and 1 pixels.
TEST(RenderTiles, SkippedPacketsChangeNoPixel) {
  Mesh m = testing::uv_sphere(0.2f, 12, 16);
  const uint32_t n = uint32_t(m.vertex_count());
  m.positions.insert(m.positions.end(), {-0.5f, 0, -0.5f, -0.49f, 0, -0.5f, 0.5f, 0, 0.5f, 0.5f, 0, -0.5f, 0.5f, 0.01f, -0.49f, -0.5f, 0, 0.5f});
  m.faces.insert(m.faces.end(), {n, n + 1, n + 2, n + 3, n + 4, n + 5});
  Mesh behind = m;
  const uint32_t b = uint32_t(behind.vertex_count());
  behind.positions.insert(behind.positions.end(), {-1, -6, -1, 1, -6, -1, 0, -6, 1});  // the camera is at y = -2.6
  behind.faces.insert(behind.faces.end(), {b, b + 1, b + 2});
  const ObjectScene skipping(std::move(m), nullptr), full(std::move(behind), nullptr);
  for (const Camera& c : {camera_at(0, -2.6, 0, 96), camera_at(0.3, -2.5, 0.6, 96)}) {
    for (int spp : {1, 3, 4, 16}) {
      RenderTimes skipped, traced;
      const ViewImages a = skipping.render(c, {spp, false, 3, true}, &skipped), f = full.render(c, {spp, false, 3, true}, &traced);
      EXPECT_EQ(traced.samples, int64_t(c.width) * c.height * (spp + 1));
      EXPECT_LT(skipped.samples, traced.samples / 4) << "most packets are out of the objects' reach";
      EXPECT_EQ(a.color, f.color);
      EXPECT_EQ(a.albedo, f.albedo);
      EXPECT_EQ(a.normal_depth, f.normal_depth);
      EXPECT_GT(coverage(a), 50);
    }
  }
}

TEST(RenderBatch, ExportsEveryColourViewAsOneFlatFolderOfOpaqueImages) {
  const std::vector<std::string> meshes = corpus_objs_below(80'000);
  ASSERT_GE(meshes.size(), 2u);
  const fs::path dir = tmp_dir("export_images");
  std::ofstream manifest(dir / "list.txt");
  manifest << meshes[0] << "\t0/10005\n" << meshes[1] << "\tplain\n";
  manifest.close();
  const std::string out = (dir / "out").string(), flat = (dir / "flat").string();
  ASSERT_EQ(testing::run_cli("render --quiet --input " + (dir / "list.txt").string() + " --out " + out +
                             " --layout gobjaverse --views 0,5 --res 64").code, 0);
  const auto r = testing::run_cli("render --export-images " + out + " --out " + flat);
  ASSERT_EQ(r.code, 0) << r.output;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(flat)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"0+10005_00000.png", "0+10005_00005.png", "plain_00000.png", "plain_00005.png"}));
  // opaque; white where the view is empty; the colour itself where it is fully covered
  for (const std::string& name : names) {
    const std::string object = name.substr(0, name.find('_')), view = name.substr(name.find('_') + 1, 5);
    std::string folder = object;
    std::replace(folder.begin(), folder.end(), '+', '/');
    const fs::path source = fs::path(out) / folder / "campos_64_v4" / view / (view + ".png");
    auto read = [](const fs::path& p) {
      auto in = OIIO::ImageInput::open(p.string());
      std::vector<uint8_t> px(size_t(in->spec().width) * in->spec().height * in->spec().nchannels);
      in->read_image(0, 0, 0, -1, OIIO::TypeDesc::UINT8, px.data());
      return std::make_pair(in->spec().nchannels, px);
    };
    const auto [sc, src] = read(source);
    const auto [fc, img] = read(fs::path(flat) / name);
    ASSERT_EQ(sc, 4);
    ASSERT_EQ(fc, 4);
    size_t empty = 0, covered = 0;
    for (size_t p = 0; p < src.size() / 4; ++p) {
      EXPECT_EQ(img[4 * p + 3], 255);
      if (src[4 * p + 3] == 0) {
        ++empty;
        EXPECT_EQ(img[4 * p], 255) << name;
      }
      if (src[4 * p + 3] == 255) {
        ++covered;
        EXPECT_EQ(img[4 * p + 1], src[4 * p + 1]) << name;
      }
    }
    EXPECT_GT(empty, 0u);
    EXPECT_GT(covered, 0u);
  }
  // a second export into the same folder, and a --tar render, are refused with the reason
  const auto again = testing::run_cli("render --export-images " + out + " --out " + flat);
  EXPECT_NE(again.code, 0);
  EXPECT_NE(again.output.find("not empty"), std::string::npos) << again.output;
  ASSERT_EQ(testing::run_cli("render --quiet --input " + meshes[0] + " --out " + (dir / "tars").string() + " --tar --views 0 --res 32").code, 0);
  const auto tars = testing::run_cli("render --export-images " + (dir / "tars").string() + " --out " + (dir / "flat2").string());
  EXPECT_NE(tars.code, 0);
  EXPECT_NE(tars.output.find("--tar"), std::string::npos) << tars.output;
}

}  // namespace
}  // namespace edgebench::render
