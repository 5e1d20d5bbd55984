// Studio shading (render --shading studio): shadows and sky occlusion on geometry whose answers
// are known, the lights' radiometry and the GGX lobe against closed forms and brute-force
// integrals, the file's normals, determinism over thread counts, the light rig's JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "cli_runner.h"
#include "edgebench/core/face_normals.h"
#include "edgebench/render/batch.h"
#include "edgebench/render/camera.h"
#include "edgebench/render/render.h"
#include "embree_scene.h"
#include "microfacet.h"
#include "studio_lighting.h"
#include "test_meshes.h"

namespace edgebench::render {
namespace {
namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// Square [-h, h]^2 at height z, facing +Z (counter-clockwise seen from above); appended to m.
void add_floor(Mesh& m, float h, float z) {
  const uint32_t base = uint32_t(m.vertex_count());
  m.positions.insert(m.positions.end(), {-h, -h, z, h, -h, z, h, h, z, -h, h, z});
  m.faces.insert(m.faces.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

// A wall in the plane x = 0.3, y in [-1, 1], z in [0, 2], facing -X (toward the floor's centre); appended to m.
void add_wall(Mesh& m) {
  const uint32_t b = uint32_t(m.vertex_count());
  m.positions.insert(m.positions.end(), {0.3f, -1, 0, 0.3f, -1, 2, 0.3f, 1, 2, 0.3f, 1, 0});
  m.faces.insert(m.faces.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
}

struct Lattice {
  Mesh mesh;
  std::vector<float> normals;
  std::unique_ptr<EmbreeScene> bvh;
  std::unique_ptr<SurfaceLighting> lighting;
  explicit Lattice(Mesh m, StudioLights lights = {}) : mesh(std::move(m)) {
    const float zero[3] = {0, 0, 0};
    face_normals(mesh, zero, normals);
    bvh = std::make_unique<EmbreeScene>(mesh);
    static const std::vector<float> none;
    lighting = std::make_unique<SurfaceLighting>(mesh, *bvh, normals.data(), none, lights, 1.0 / 256);
  }
  std::pair<float, float> at(unsigned face, bool back, float u, float v) const {
    float key = -1, sky = -1;
    lighting->at(face, back, u, v, key, sky);
    return {key, sky};
  }
};

TEST(StudioLattice, AnOpenFloorSeesTheKeyAndTheWholeSky) {
  Mesh m;
  add_floor(m, 0.5f, 0);
  const Lattice l(m);
  for (float u : {0.0f, 0.2f, 0.5f})
    for (float v : {0.0f, 0.3f}) {
      const auto [key, sky] = l.at(0, false, u, v);
      EXPECT_EQ(key, 1.0f) << u << " " << v;
      EXPECT_EQ(sky, 1.0f) << u << " " << v;
      // Its underside faces away from the key sun (no light, whatever the rays), and sees the lower sky whole.
      const auto [key_back, sky_back] = l.at(0, true, u, v);
      EXPECT_EQ(key_back, 0.0f);
      EXPECT_EQ(sky_back, 1.0f);
    }
}

TEST(StudioLattice, APlateBetweenTheKeySunAndTheFloorCastsItsShadow) {
  StudioLights lights;
  Mesh m;
  add_floor(m, 0.5f, 0);
  // A 0.1-wide plate 0.2 above the floor on the key light's line through floor point (0.1, -0.1, 0).
  const float k[3] = {lights.key_direction[0], lights.key_direction[1], lights.key_direction[2]};
  const float t = 0.2f / (k[2] / std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]));
  const float n = std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
  const float cx = 0.1f + t * k[0] / n, cy = -0.1f + t * k[1] / n;
  const uint32_t b = uint32_t(m.vertex_count());
  m.positions.insert(m.positions.end(), {cx - 0.05f, cy - 0.05f, 0.2f, cx + 0.05f, cy - 0.05f, 0.2f, cx + 0.05f, cy + 0.05f, 0.2f,
                                         cx - 0.05f, cy + 0.05f, 0.2f});
  m.faces.insert(m.faces.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  const Lattice l(m, lights);
  // (0.1, -0.1) is corner 0 + 0.2 (corner 1 - corner 0) + 0.4 (corner 2 - corner 0) of face 0.
  const auto [key_under, sky_under] = l.at(0, false, 0.2f, 0.4f);
  EXPECT_EQ(key_under, 0.0f);
  EXPECT_GT(sky_under, 0.9f) << "a plate 0.1 wide 0.3 away hides little of the sky (about 1.4% cosine-weighted)";
  // Far from the plate's shadow: lit. (-0.4, 0.4) lies in face 1: corner 0 + 0.1 (c1 - c0) + 0.8 (c2 - c0) of (0, 2, 3).
  const auto [key_far, sky_far] = l.at(1, false, 0.1f, 0.8f);
  EXPECT_EQ(key_far, 1.0f);
}

TEST(StudioLattice, AFloorPointBesideATallWallSeesAboutHalfTheSky) {
  Mesh m;
  add_floor(m, 0.5f, 0);
  add_wall(m);
  const Lattice l(m);
  // Floor point (0.29, 0) in face 0 (corners (-.5,-.5), (.5,-.5), (.5,.5)): u = x - y, v = y + 0.5.
  const auto [key_near, sky_near] = l.at(0, false, 0.29f - 0.0f, 0.5f);
  // Every direction with a +X component meets the wall (nearly: it is 0.01 away, 2 high, 2 long): half the
  // cosine-weighted sky, up to the 16 rays' resolution.
  EXPECT_NEAR(sky_near, 0.5f, 0.1f);
  // Farther from it (0.75 away, where the wall still fills a wide cone), a point sees more.
  const auto [key_far, sky_far] = l.at(1, false, 0.05f, 0.5f);  // (-0.45, 0.05): corners (-.5,-.5), (.5,.5), (-.5,.5)
  EXPECT_GT(sky_far, sky_near + 0.1f);
  EXPECT_LT(sky_far, 0.95f);
  (void)key_near, (void)key_far;
}

TEST(StudioLattice, ValuesDoNotDependOnTheOrderPointsAreAskedFor) {
  Mesh m;
  add_floor(m, 0.5f, 0);
  add_wall(m);
  const Lattice forward(m), backward(m);
  std::vector<std::pair<float, float>> a, z;
  for (int i = 0; i <= 20; ++i) a.push_back(forward.at(0, false, 0.02f * float(i), 0.5f * (1 - 0.04f * float(i))));
  for (int i = 20; i >= 0; --i) z.push_back(backward.at(0, false, 0.02f * float(i), 0.5f * (1 - 0.04f * float(i))));
  std::reverse(z.begin(), z.end());
  EXPECT_EQ(a, z);
}

// The lobe's albedo table against a brute-force integral of ggx_reflection (uniform hemisphere sampling).
TEST(StudioMicrofacet, DirectionalAlbedoEqualsTheIntegralOfTheLobe) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(0, 1);
  for (float nv : {0.2f, 0.5f, 0.9f})
    for (float alpha : {0.25f, 0.5f, 1.0f}) {
      const double vx = std::sqrt(1 - nv * nv);
      double sum = 0;
      const int n = 400000;
      for (int i = 0; i < n; ++i) {
        const double z = uniform(rng), phi = 2 * kPi * uniform(rng), r = std::sqrt(1 - z * z);
        const double lx = r * std::cos(phi), ly = r * std::sin(phi), lz = z;
        double hx = lx + vx, hy = ly, hz = lz + nv;
        const double hl = std::sqrt(hx * hx + hy * hy + hz * hz);
        hx /= hl, hy /= hl, hz /= hl;
        sum += ggx_reflection(float(lz), nv, float(hz), alpha) * 2 * kPi;  // pdf 1 / (2 pi)
      }
      EXPECT_NEAR(ggx_directional_albedo(nv, alpha), sum / n, 0.02 * sum / n + 0.002) << "nv " << nv << " alpha " << alpha;
    }
}

Camera above(int res) {
  const double origin[3] = {0, 0, 2}, target[3] = {0, 0, 0}, up[3] = {0, 1, 0};
  return look_at(origin, target, up, res);
}

float srgb(float linear) {
  linear = std::clamp(linear, 0.0f, 1.0f);
  return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1 / 2.4f) - 0.055f;
}
float tone(float x, float white) { return std::min(x * (1 + x / (white * white)) / (1 + x), 1.0f); }

// A floor of roughness 1 (D = 1 / pi) seen from straight above at its centre pixel: Lambert plus
// GGX in closed form, then the tone curve and sRGB.
TEST(StudioShading, AFloorUnderTheSunsHasTheClosedFormRadiance) {
  Mesh m;
  add_floor(m, 0.5f, 0);
  Material grey;
  grey.base_color[0] = grey.base_color[1] = grey.base_color[2] = 0.6f;
  grey.roughness = 1.0f;
  m.materials = {grey};
  m.face_material = {0, 0};
  ObjectScene scene(m, nullptr);
  RenderOptions o;
  o.shading = Shading::studio;
  o.spp = 4;
  o.lights.key_direction[0] = o.lights.key_direction[1] = 0, o.lights.key_direction[2] = 1;
  o.lights.key_irradiance = 2.0f, o.lights.fill_irradiance = 0, o.lights.environment = 0;
  const Camera c = above(64);
  const ViewImages key_only = scene.render(c, o);
  const size_t centre = 4 * (size_t(32) * 64 + 32);
  // At the centre nl = nv = nh = 1 (to 1e-3): G1 = 2 c / (c + 1) = 1, D = 1 / pi.
  const float expected_key = 2.0f * (0.6f / float(kPi) + 0.04f / (4 * float(kPi)));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(key_only.color[centre + size_t(k)], 255 * srgb(tone(expected_key, o.lights.white)), 1.5);
  // The sky alone: the albedo times its radiance plus the lobe's albedo at nv = 1.
  RenderOptions sky = o;
  sky.lights.key_irradiance = 0, sky.lights.environment = 0.5f;
  ObjectScene sky_scene(m, nullptr);
  const ViewImages sky_only = sky_scene.render(c, sky);
  const float expected_sky = 0.5f * (0.6f + 0.04f * ggx_directional_albedo(1.0f, 1.0f));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(sky_only.color[centre + size_t(k)], 255 * srgb(tone(expected_sky, o.lights.white)), 1.5);
  EXPECT_NE(key_only.color[centre], sky_only.color[centre]) << "the two closed forms differ (either comparison can fail)";
  // Views of one object share one rig: another is refused.
  EXPECT_THROW(scene.render(c, sky), std::invalid_argument);
}

// Mean angle (degrees) between the EXR's normals and the true sphere's normal where each pixel's
// centre ray meets the sphere.
double mean_normal_error(const ViewImages& v, const Camera& c) {
  double sum = 0;
  int count = 0;
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) {
      const float* nd = &v.normal_depth[4 * (size_t(y) * v.width + x)];
      if (nd[3] <= 0) continue;
      double d[3];
      for (int k = 0; k < 3; ++k) d[k] = c.z[k] + (x + 0.5 - c.cx) / c.fx * c.x[k] + (y + 0.5 - c.cy) / c.fy * c.y[k];
      double dd = 0, od = 0, oo = 0;
      for (int k = 0; k < 3; ++k) dd += d[k] * d[k], od += c.origin[k] * d[k], oo += c.origin[k] * c.origin[k];
      const double disc = od * od - dd * (oo - 0.25);
      if (disc <= 0) continue;
      const double t = (-od - std::sqrt(disc)) / dd;
      double truth[3], dot = 0;
      for (int k = 0; k < 3; ++k) truth[k] = (c.origin[k] + t * d[k]) / 0.5;
      const double n[3] = {-nd[0], -nd[2], nd[1]};  // back from SPEC 6's (-X, +Z, -Y)
      for (int k = 0; k < 3; ++k) dot += n[k] * truth[k];
      sum += std::acos(std::clamp(dot, -1.0, 1.0)) * 180 / kPi;
      ++count;
    }
  return count ? sum / count : 1e9;
}

TEST(StudioShading, TheFilesNormalsAreInterpolatedAndFlatFacesKeepTheirOwn) {
  const Camera c = [] {
    const double origin[3] = {1.2, -2.0, 0.9}, target[3] = {0, 0, 0}, up[3] = {0, 0, 1};
    return look_at(origin, target, up, 128);
  }();
  RenderOptions o;
  o.shading = Shading::studio;
  const Mesh with_normals = testing::uv_sphere(0.5f, 12, 24, true), without = testing::uv_sphere(0.5f, 12, 24);
  ObjectScene smooth(with_normals, nullptr), bare(without, nullptr), forced(with_normals, nullptr);
  const double smooth_error = mean_normal_error(smooth.render(c, o), c);
  const double bare_error = mean_normal_error(bare.render(c, o), c);
  RenderOptions flat = o;
  flat.file_normals = false;
  const double forced_error = mean_normal_error(forced.render(c, flat), c);
  EXPECT_LT(smooth_error, 1.0) << "the file's normals, interpolated";
  EXPECT_GT(bare_error, 2.5) << "each face's own normal (15-degree facets)";
  EXPECT_NEAR(forced_error, bare_error, 1e-9) << "--normals flat ignores the file's normals";
}

TEST(StudioBatch, OutputsAreIdenticalForOneAndTwoThreads) {
  const fs::path in = testing::scratch("studio-det-in");
  {
    std::ofstream obj(in / "ball.obj");
    const Mesh s = testing::uv_sphere(0.5f, 12, 24, true);
    for (size_t v = 0; v < s.vertex_count(); ++v)
      obj << "v " << s.positions[3 * v] << ' ' << s.positions[3 * v + 1] << ' ' << s.positions[3 * v + 2] << "\nvn " << s.normals[3 * v]
          << ' ' << s.normals[3 * v + 1] << ' ' << s.normals[3 * v + 2] << '\n';
    for (size_t f = 0; f < s.face_count(); ++f)
      obj << "f " << s.faces[3 * f] + 1 << "//" << s.faces[3 * f] + 1 << ' ' << s.faces[3 * f + 1] + 1 << "//" << s.faces[3 * f + 1] + 1
          << ' ' << s.faces[3 * f + 2] + 1 << "//" << s.faces[3 * f + 2] + 1 << '\n';
  }
  {
    std::ofstream obj(in / "tetra.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  }
  std::map<std::string, std::string> runs[2];
  for (int threads : {1, 2}) {
    const fs::path out = testing::scratch("studio-det-out" + std::to_string(threads));
    const auto r = testing::run_cli("render --shading studio --input " + in.string() + " --out " + out.string() +
                                    " --views 0,18,25,33 --res 96 --spp 4 --quiet --threads " + std::to_string(threads));
    ASSERT_EQ(r.code, 0) << r.output;
    runs[threads - 1] = testing::folder_contents(out);
  }
  EXPECT_EQ(runs[0].size(), 2u * (4 * 4) + 3);  // 2 objects x 4 views x 4 files, index, failures, render's marker
  EXPECT_TRUE(runs[0] == runs[1]);
}

TEST(StudioLights, TheRigReadsFromJsonAndBadFieldsAreRefusedByName) {
  const StudioLights l = studio_lights_from_json(R"({"key_irradiance": 1.5, "fill_direction": [0, 1, 0], "white": 3})");
  EXPECT_EQ(l.key_irradiance, 1.5f);
  EXPECT_EQ(l.fill_direction[1], 1.0f);
  EXPECT_EQ(l.white, 3.0f);
  EXPECT_EQ(l.environment, StudioLights{}.environment) << "fields left out keep their values";
  for (const char* bad : {R"({"key_irradiance": -1})", R"({"key_direction": [0, 0, 0]})", R"({"key_direction": [1, 2]})",
                          R"({"brightness": 2})", R"({"white": 0})", R"({"environment": "bright"})", "[1, 2]", "{"}) {
    EXPECT_THROW(studio_lights_from_json(bad), std::invalid_argument) << bad;
  }
  try {
    studio_lights_from_json(R"({"brightness": 2})");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("brightness"), std::string::npos) << e.what();
  }
  const fs::path dir = testing::scratch("studio-lights");
  std::ofstream(dir / "bad.json") << R"({"key_irradiance": -1})";
  std::ofstream(dir / "a.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const auto r = testing::run_cli("render --shading studio --lights " + (dir / "bad.json").string() + " --input " + (dir / "a.obj").string() +
                                  " --out " + (dir / "out").string() + " --views 0 --res 32 --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.json"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace edgebench::render
