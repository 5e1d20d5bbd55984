// glTF as the web ships it (issue 15): a conformance corpus made in the test from
// development-corpus meshes (assimp export -> GLB, then Debian's gltfpack and, when
// scripts/install-deps.sh could install it from npm, glTF-Transform), every variant loaded and
// compared with its uncompressed source; plus hand-written files for the features the tools
// do not produce (sparse accessors, skins, instancing nodes, vertex colours, texture transform).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <tuple>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "cli_runner.h"
#include "edgebench/batch/inputs.h"
#include "edgebench/load/load.h"
#include "edgebench/load/load_isolated.h"
#include "edgebench/core/text_file.h"
#include "edgebench/core/quantize.h"
#include "edgebench/core/similarity.h"
#include "edgebench/render/camera.h"
#include "edgebench/render/render.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "textures.h"

namespace edgebench {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// {in} and {out} are replaced by the source and the variant. position_bits: the quantization
// the tool applies to positions (0: none, the variant must be exact). keeps_face_order: the
// tool writes the triangles in their order; the tokenizers' tie-breaks follow the input's face
// order (SPEC 3, as the published code does), so only then are the token counts equal too.
// quantizes_weights: skin weights are stored in 8 (gltfpack, even with -noq) or 12 bits
// (Draco), which moves skinned vertices by more than a position step; such variants of skinned
// sources are not compared. rewrites_hidden_texels: the codec replaces the colour of fully
// transparent texels (WebP lossless without "exact"), which bilinear filtering blends into
// visible pixels.
struct Variant {
  const char* name;
  const char* command;
  int position_bits;
  bool keeps_face_order;
  bool quantizes_weights = false;
  bool rewrites_hidden_texels = false;
};

const Variant kVariants[] = {
    {"gltfpack_noq", "gltfpack -noq -i {in} -o {out}", 0, false, true},
    {"gltfpack_quantized", "gltfpack -i {in} -o {out}", 14, false, true},
    {"gltfpack_vp16_normalized", "gltfpack -vp 16 -vpn -i {in} -o {out}", 16, false, true},
    {"gltfpack_c", "gltfpack -c -i {in} -o {out}", 14, false, true},
    {"gltfpack_cc", "gltfpack -cc -i {in} -o {out}", 14, false, true},
    {"gltfpack_cf_fallback", "gltfpack -cf -i {in} -o {out}", 14, false, true},
    {"gltfpack_kn", "gltfpack -kn -i {in} -o {out}", 14, false, true},
    {"gltfpack_km", "gltfpack -km -i {in} -o {out}", 14, false, true},
    {"gltfpack_mi", "gltfpack -mi -i {in} -o {out}", 14, false, true},
    {"gt_quantize", "{gt} quantize {in} {out}", 14, true, true},
    {"gt_meshopt", "{gt} meshopt {in} {out}", 14, false, true},
    {"gt_draco", "{gt} draco {in} {out}", 14, false, true},
    {"gt_instance", "{gt} instance {in} {out} --min 2", 0, true},
    {"gt_weld", "{gt} weld {in} {out}", 0, true},
    {"gt_reorder", "{gt} reorder {in} {out}", 0, false},
    {"gt_webp_lossless", "{gt} webp {in} {out} --lossless true", 0, true, false, true},
};

void PrintTo(const Variant& v, std::ostream* os) { *os << v.name; }  // ctest's test names

std::string gltf_transform() {
  if (const char* env = std::getenv("EDGEBENCH_GLTF_TRANSFORM")) return env;
  const fs::path p = fs::path(EDGEBENCH_SOURCE_DIR) / ".cache/npm/node_modules/.bin/gltf-transform";
  return fs::exists(p) ? p.string() : "";
}

std::string replaced(std::string s, const std::string& key, const std::string& value) {
  for (size_t at; (at = s.find(key)) != std::string::npos;) s.replace(at, key.size(), value);
  return s;
}

bool run_quietly(const std::string& cmd) { return std::system((cmd + " > /dev/null 2>&1").c_str()) == 0; }

// The conformance corpus is made once and shared by the test processes ctest runs in
// parallel: each file is written under a name of this process, then renamed into place.
bool make_once(const fs::path& target, const std::function<bool(const std::string& tmp)>& make) {
  if (fs::exists(target)) return true;
  const fs::path tmp = target.parent_path() / (target.stem().string() + "." + std::to_string(::getpid()) + target.extension().string());
  if (!make(tmp.string())) return false;
  fs::rename(tmp, target);
  return true;
}

// One source mesh of the conformance corpus: its GLB beside copies of its folder's images.
struct Source {
  std::string corpus_file, glb;
  bool textured = false;  // a base colour texture that resolves
  bool skinned = false;   // the GLB has a skin
};

// EDGEBENCH_GLTF_SOURCES=DIR builds the corpus from another folder (docs/GLTF.md: the second
// and third corpora).
std::string source_folder() {
  const char* env = std::getenv("EDGEBENCH_GLTF_SOURCES");
  return env && *env ? env : EDGEBENCH_CORPUS;
}

const std::vector<Source>& sources() {
  static const std::vector<Source> s = [] {
    std::vector<Source> out;
    const auto files = list_mesh_files(source_folder());
    std::vector<std::string> picked;
    for (const auto& f : files)
      if (f.find("fir1.ac") != std::string::npos) picked.push_back(f);  // textured (AC3D + PNG)
    const size_t stride = std::max<size_t>(1, files.size() / 80);
    for (size_t i = 0; i < files.size(); i += stride) picked.push_back(files[i]);
    for (const std::string& file : picked) {
      const fs::path dir = fs::path(EDGEBENCH_TEST_TMP) / "gltf-variants" / std::to_string(std::hash<std::string>()(file));
      fs::create_directories(dir);
      for (const auto& e : fs::directory_iterator(fs::path(file).parent_path()))
        for (const char* ext : {".png", ".jpg", ".jpeg"})
          if (e.path().extension() == ext)
            make_once(dir / e.path().filename(), [&](const std::string& tmp) { return fs::copy_file(e.path(), tmp); });
      const std::string glb = (dir / "source.glb").string();
      if (!make_once(glb, [&](const std::string& tmp) { return run_quietly("assimp export '" + file + "' '" + tmp + "' -fglb2"); }))
        continue;
      try {
        // Only sources whose textures resolve: the tools refuse (glTF-Transform) or blank
        // (gltfpack) an image they cannot find.
        const Mesh m = load_mesh(glb);
        const bool textures_found = std::all_of(m.materials.begin(), m.materials.end(), [](const Material& x) {
          return x.base_color_texture.empty() || !x.texture_file.empty() || x.texture_image >= 0;
        });
        if (m.face_count() > 4000 || !textures_found) continue;
        const bool textured = std::any_of(m.materials.begin(), m.materials.end(), [](const Material& x) { return !x.base_color_texture.empty(); });
        out.push_back({file, glb, textured, read_whole_file(glb).find("\"skins\"") != std::string::npos});
        if (out.size() == 14) break;
      } catch (const MeshError&) {
        continue;
      }
    }
    return out;
  }();
  return s;
}

// The variant's file beside its source, made once; empty when its tool is not installed or
// refuses the source (glTF-Transform does for some of the assimp test models).
std::string variant_file(const Source& s, const Variant& v) {
  const std::string out = (fs::path(s.glb).parent_path() / (std::string(v.name) + ".glb")).string();
  std::string cmd = v.command;
  if (cmd.find("{gt}") != std::string::npos) {
    if (gltf_transform().empty()) return "";
    cmd = replaced(cmd, "{gt}", gltf_transform());
  }
  const bool made = make_once(out, [&](const std::string& tmp) {
    return run_quietly(replaced(replaced(cmd, "{in}", "'" + s.glb + "'"), "{out}", "'" + tmp + "'"));
  });
  return made ? out : "";
}

using Triangle = std::array<std::array<double, 3>, 3>;

// The triangles with area: tools drop ones whose corners coincide (gltfpack does), and so does
// clean_mesh before anything uses them.
std::vector<Triangle> triangles(const Mesh& m) {
  std::vector<Triangle> out;
  for (size_t f = 0; f < m.face_count(); ++f) {
    Triangle t;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) t[k][c] = m.positions[3 * m.faces[3 * f + k] + c];
    if (t[0] != t[1] && t[1] != t[2] && t[2] != t[0]) out.push_back(t);
  }
  return out;
}

struct Match {
  size_t unmatched_source = 0, unmatched_variant = 0;
  double max_error = 0;  // Chebyshev distance of matched corners
};

// One-to-one matching of triangles whose corners lie within `tol` of each other in the same
// cyclic order (the same winding). Candidates come from a grid of triangle centroids.
Match match_triangles(const std::vector<Triangle>& a, const std::vector<Triangle>& b, double tol, double cell) {
  auto key = [&](const Triangle& t) {
    std::array<long, 3> k;
    for (int c = 0; c < 3; ++c) k[c] = long(std::floor((t[0][c] + t[1][c] + t[2][c]) / 3 / cell));
    return k;
  };
  std::map<std::array<long, 3>, std::vector<size_t>> grid;
  for (size_t i = 0; i < a.size(); ++i) grid[key(a[i])].push_back(i);
  std::vector<bool> used(a.size(), false);
  Match m;
  for (const Triangle& t : b) {
    const auto k = key(t);
    double best = tol;
    long found = -1;
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == grid.end()) continue;
          for (size_t i : it->second)
            for (int r = 0; r < 3 && !used[i]; ++r) {
              double e = 0;
              for (int q = 0; q < 3; ++q)
                for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(a[i][(q + r) % 3][c] - t[q][c]));
              if (e <= best) best = e, found = long(i);
            }
        }
    if (found < 0) {
      ++m.unmatched_variant;
      continue;
    }
    used[size_t(found)] = true;
    m.max_error = std::max(m.max_error, best);
  }
  m.unmatched_source = size_t(std::count(used.begin(), used.end(), false));
  return m;
}

double longest_side(const Mesh& m) {
  double lo[3], hi[3];
  bounding_box(m, lo, hi);
  return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
}

class GltfVariant : public ::testing::TestWithParam<Variant> {};

render::DecodedImage first_texture(const Mesh& m) {
  for (const Material& x : m.materials) {
    std::string bytes;
    if (!x.texture_file.empty()) {
      std::ifstream in(x.texture_file, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), {});
    } else if (x.texture_image >= 0) {
      bytes.assign(m.images[x.texture_image].bytes.begin(), m.images[x.texture_image].bytes.end());
    } else {
      continue;
    }
    render::DecodedImage image;
    std::string error;
    EXPECT_TRUE(render::decode_image(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), "", image, error)) << error;
    return image;
  }
  ADD_FAILURE() << "no texture";
  return {};
}

// The texture as the renderer decodes it: every texel with alpha > 0 identical.
void expect_same_visible_texels(const Mesh& source, const Mesh& variant) {
  const render::DecodedImage a = first_texture(source), b = first_texture(variant);
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  size_t visible = 0, differ = 0;
  for (size_t i = 0; i + 3 < a.rgba.size(); i += 4)
    if (a.rgba[i + 3] > 0) ++visible, differ += !std::equal(&a.rgba[i], &a.rgba[i] + 4, &b.rgba[i]);
  EXPECT_GT(visible, 1000u);
  EXPECT_EQ(differ, 0u);
}

// Every variant of every source: the same triangles with the same winding, each corner within
// the quantization step the variant declares (exact variants: within float rounding of baked
// transforms), and for exact variants the same quantized mesh and Table 1 figures.
TEST_P(GltfVariant, LoadsToTheTrianglesOfItsSource) {
  const Variant& v = GetParam();
  ASSERT_GE(sources().size(), 8u) << "no corpus at " << source_folder() << "? run scripts/fetch-corpus.sh";
  if (std::string(v.command).find("{gt}") != std::string::npos && gltf_transform().empty())
    GTEST_SKIP() << "glTF-Transform not installed (scripts/install-deps.sh installs it from npm)";
  size_t checked = 0, identical_after_quantization = 0, faces = 0, refused = 0, skinned = 0;
  double worst_steps = 0;
  for (const Source& s : sources()) {
    if (s.skinned && v.quantizes_weights) {
      ++skinned;
      continue;
    }
    const std::string file = variant_file(s, v);
    if (file.empty()) {
      ++refused;
      continue;
    }
    const Mesh a = load_mesh(s.glb, {.keep_attributes = false});
    Mesh b;
    ASSERT_NO_THROW(b = load_mesh(file, {.keep_attributes = false})) << file;
    const double side = longest_side(a);
    const double step = v.position_bits ? side / ((1 << v.position_bits) - 1) : side * 1e-6;
    const Match m = match_triangles(triangles(a), triangles(b), step, std::max(4 * step, side / 256));
    EXPECT_EQ(m.unmatched_variant, 0u) << file << " (" << s.corpus_file << "): triangles not in the source";
    EXPECT_EQ(m.unmatched_source, 0u) << file << " (" << s.corpus_file << "): source triangles missing";
    worst_steps = std::max(worst_steps, m.max_error / step);
    const PreparedMesh pa = prepare_mesh(a), pb = prepare_mesh(b);
    const bool identical = same_triangles(pa.quantized, pb.quantized, true);
    identical_after_quantization += identical;
    if (v.position_bits == 0) {
      EXPECT_TRUE(identical) << file << ": a lossless variant quantizes differently";
    }
    if (v.position_bits == 0 && v.keeps_face_order) {
      for (TokenizerKind k : all_tokenizers()) {
        const TokenizedMesh ta = encode_mesh(k, tokenizer_input(k, pa)), tb = encode_mesh(k, tokenizer_input(k, pb));
        EXPECT_EQ(ta.tokens.size(), tb.tokens.size()) << file << " " << tokenizer_name(k);
        EXPECT_EQ(ta.subsequences, tb.subsequences) << file << " " << tokenizer_name(k);
      }
    }
    faces += a.face_count();
    ++checked;
  }
  std::cout << "variant " << v.name << ": " << checked << " meshes, " << faces << " triangles, worst corner "
            << worst_steps << " steps, identical after 512-bin quantization " << identical_after_quantization << "/" << checked
            << (refused ? ", " + std::to_string(refused) + " sources the tool refused" : "")
            << (skinned ? ", " + std::to_string(skinned) + " skinned sources not compared" : "") << "\n";
  EXPECT_GE(checked, sources().size() * 3 / 4) << "most sources compared";
}

// Albedo of textured sources: the same views within 1/255 mean (texture embedding, quantized
// UVs with their KHR_texture_transform, spec-gloss diffuse, WebP).
TEST_P(GltfVariant, RendersTheAlbedoOfItsSource) {
  const Variant& v = GetParam();
  const auto found = std::find_if(sources().begin(), sources().end(), [](const Source& x) { return x.textured; });
  if (found == sources().end() && source_folder() != EDGEBENCH_CORPUS) GTEST_SKIP() << "no textured source in " << source_folder();
  ASSERT_NE(found, sources().end()) << "no textured source (the development corpus has fir1.ac)";
  const Source& s = *found;
  if (std::string(v.command).find("{gt}") != std::string::npos && gltf_transform().empty()) GTEST_SKIP() << "glTF-Transform not installed";
  const std::string file = variant_file(s, v);
  ASSERT_FALSE(file.empty()) << v.command << " refused " << s.glb;
  if (v.rewrites_hidden_texels) return expect_same_visible_texels(load_mesh(s.glb), load_mesh(file));
  std::vector<std::string> warnings;
  const render::ObjectScene a(render::to_render_frame(load_mesh(s.glb)), &warnings);
  const render::ObjectScene b(render::to_render_frame(load_mesh(file)), &warnings);
  EXPECT_TRUE(warnings.empty()) << ::testing::PrintToString(warnings);
  render::ViewLayoutOptions layout;
  layout.resolution = 96;
  double sum = 0, textured = 0;
  size_t samples = 0;
  for (const render::Camera& c : render::make_view_cameras(render::parse_views("0,6,12,18,27,30"), s.glb, layout)) {
    const render::ViewImages x = a.render(c, {}), y = b.render(c, {});
    for (size_t i = 0; i < x.albedo.size(); ++i) {
      sum += std::abs(int(x.albedo[i]) - int(y.albedo[i]));
      if (i % 4 != 3 && x.albedo[i - i % 4 + 3] == 255) textured += x.albedo[i] != x.albedo[i - i % 4];
    }
    samples += x.albedo.size();
  }
  EXPECT_GT(textured, 100) << "the source's albedo is textured (not one colour)";
  EXPECT_LE(sum / samples, 1.0) << file << ": mean albedo difference in 1/255";
  std::cout << "variant " << v.name << ": mean albedo difference " << sum / samples << " /255\n";
}

INSTANTIATE_TEST_SUITE_P(Conformance, GltfVariant, ::testing::ValuesIn(kVariants),
                         [](const auto& info) { return std::string(info.param.name); });

// prep over one folder holding every variant of every source and a file that needs an
// extension edgebench cannot read: every input is a sample or a failure line, the failure
// names the extension, and each source's copies are duplicates of the first one (exact or,
// for re-quantized copies, by shape).
TEST(GltfVariantsInPrep, EveryInputAccountedForAndCopiesDedupedToTheirSource) {
  const fs::path dir = testing::scratch("gltf-variants-prep"), in = dir / "in", out = dir / "out";
  fs::remove_all(dir);
  fs::create_directories(in);
  size_t files = 0;
  for (size_t k = 0; k < sources().size(); ++k) {
    const fs::path from = fs::path(sources()[k].glb).parent_path();
    for (const Variant& v : kVariants) variant_file(sources()[k], v);  // a refused variant is simply absent
    fs::create_directories(in / std::to_string(k));
    for (const auto& e : fs::directory_iterator(from)) {
      if (e.path().extension() == ".glb") ++files;
      if (e.path().extension() == ".glb" || e.path().extension() == ".bin")  // gltfpack -cf's fallback buffer
        fs::copy_file(e.path(), in / std::to_string(k) / e.path().filename());
    }
  }
  std::ofstream(in / "zz-basisu.gltf") << R"({"asset":{"version":"2.0"},"extensionsUsed":["KHR_texture_basisu"],
      "extensionsRequired":["KHR_texture_basisu"],"meshes":[],"nodes":[],"scenes":[{"nodes":[]}]})";
  ++files;
  const auto r = testing::run_cli("prep --quiet --points 64 --input " + in.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const json index = json::parse(std::ifstream(out / "index.json"));
  std::ifstream log(out / "failures.jsonl");
  std::vector<json> failures;
  for (std::string line; std::getline(log, line);) failures.push_back(json::parse(line));
  EXPECT_EQ(index.at("inputs").get<size_t>(), files);
  EXPECT_EQ(index.at("samples").get<size_t>() + failures.size(), files);
  EXPECT_EQ(index.at("samples").get<size_t>(), sources().size()) << "one sample per source";
  for (const json& f : failures) {
    const std::string uid = f.at("uid"), reason = f.at("reason");
    if (f.at("stage") == "dedupe") {
      const std::string group = uid.substr(0, uid.find('/') + 1);
      EXPECT_NE(reason.find("duplicate of " + group), std::string::npos) << uid << ": " << reason;
    } else {
      EXPECT_EQ(uid, "zz-basisu.gltf") << reason;
      EXPECT_NE(reason.find("uses KHR_texture_basisu, not supported"), std::string::npos) << reason;
    }
  }
}

// --- hand-written files ---------------------------------------------------------------------------

std::string base64(const std::string& bytes) {
  const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t n = uint32_t(uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) n |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) n |= uint8_t(bytes[i + 2]);
    out += abc[n >> 18], out += abc[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? abc[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? abc[n & 63] : '=';
  }
  return out;
}

// A glTF whose one buffer is built from typed arrays: add() returns the bufferView index.
struct GltfBuilder {
  json j = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"bufferViews", json::array()}, {"accessors", json::array()}};
  std::string bin;

  template <typename T>
  size_t view(const std::vector<T>& values) {
    bin.resize((bin.size() + 3) / 4 * 4, '\0');
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", values.size() * sizeof(T)}});
    bin.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
    return j["bufferViews"].size() - 1;
  }
  template <typename T>
  size_t accessor(const std::vector<T>& values, int component_type, const char* type, int width, bool normalized = false) {
    json a = {{"bufferView", view(values)}, {"componentType", component_type}, {"count", values.size() / width}, {"type", type}};
    if (normalized) a["normalized"] = true;
    j["accessors"].push_back(a);
    return j["accessors"].size() - 1;
  }
  static const std::string& dir() {
    static const std::string d = testing::process_scratch("gltf-hand");
    return d;
  }
  std::string write(const std::string& name) {
    j["buffers"] = {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
    const std::string path = dir() + "/" + name;
    std::ofstream(path) << j.dump();
    return path;
  }
};

// A unit quad in z = 0, two triangles; mesh 0 of the builder.
GltfBuilder quad() {
  GltfBuilder g;
  const size_t pos = g.accessor(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, 5126, "VEC3", 3);
  const size_t idx = g.accessor(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, 5123, "SCALAR", 1);
  g.j["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", pos}}}, {"indices", idx}}}}}};
  g.j["nodes"] = {{{"mesh", 0}}};
  g.j["scenes"] = {{{"nodes", {0}}}};
  return g;
}

std::vector<std::array<float, 3>> corners(const Mesh& m) {
  std::vector<std::array<float, 3>> out;
  for (uint32_t f : m.faces) out.push_back({m.positions[3 * f], m.positions[3 * f + 1], m.positions[3 * f + 2]});
  std::sort(out.begin(), out.end());
  return out;
}

TEST(GltfFeatures, SparseAccessorReplacesItsElements) {
  GltfBuilder g = quad();
  const size_t indices = g.view(std::vector<uint16_t>{2, 0}), values = g.view(std::vector<float>{2, 3, 0});
  g.j["accessors"][0]["sparse"] = {{"count", 1}, {"indices", {{"bufferView", indices}, {"componentType", 5123}}},
                                   {"values", {{"bufferView", values}}}};
  const Mesh m = load_mesh(g.write("sparse.gltf"));
  ASSERT_EQ(m.face_count(), 2u);
  const auto c = corners(m);
  EXPECT_NE(std::find(c.begin(), c.end(), std::array<float, 3>{2, 3, 0}), c.end()) << "vertex 2 replaced";
  EXPECT_EQ(std::find(c.begin(), c.end(), std::array<float, 3>{1, 1, 0}), c.end()) << "its old position gone";
}

TEST(GltfFeatures, OneMeshUsedByTwoNodesAndByGpuInstancesLoadsEveryCopy) {
  GltfBuilder g = quad();
  g.j["nodes"] = {{{"mesh", 0}, {"translation", {10, 0, 0}}}, {{"mesh", 0}, {"scale", {1, 1, 2}}, {"translation", {0, 0, 5}}}};
  g.j["scenes"] = {{{"nodes", {0, 1}}}};
  Mesh m = load_mesh(g.write("two-nodes.gltf"));
  EXPECT_EQ(m.face_count(), 4u);
  EXPECT_EQ(corners(m).back(), (std::array<float, 3>{11, 1, 0}));
  const size_t t = g.accessor(std::vector<float>{0, 0, 0, 0, 0, 7, 0, 0, 9}, 5126, "VEC3", 3);
  g.j["nodes"] = {{{"mesh", 0}, {"translation", {1, 0, 0}}, {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", t}}}}}}}}};
  g.j["scenes"] = {{{"nodes", {0}}}};
  g.j["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
  g.j["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};
  m = load_mesh(g.write("gpu-instances.gltf"));
  EXPECT_EQ(m.face_count(), 6u);
  const auto c = corners(m);
  EXPECT_EQ(c.front(), (std::array<float, 3>{1, 0, 0}));
  EXPECT_EQ(c.back(), (std::array<float, 3>{2, 1, 9})) << "instance TRS applied in the node's space";
}

// A mirroring node (negative determinant) keeps the front side: glTF flips the winding, so the
// quad's normal stays +z after x is negated (assimp alone would give -z).
TEST(GltfFeatures, MirroredNodeKeepsTheWinding) {
  GltfBuilder g = quad();
  g.j["nodes"] = {{{"mesh", 0}, {"scale", {-1, 1, 1}}}};
  const Mesh m = load_mesh(g.write("mirrored.gltf"));
  ASSERT_EQ(m.face_count(), 2u);
  for (size_t f = 0; f < 2; ++f) {
    const float* a = &m.positions[3 * m.faces[3 * f]];
    const float* b = &m.positions[3 * m.faces[3 * f + 1]];
    const float* c = &m.positions[3 * m.faces[3 * f + 2]];
    const float nz = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    EXPECT_GT(nz, 0) << "face " << f;
    EXPECT_LE(a[0], 0.0f);
  }
}

TEST(GltfFeatures, SkinnedMeshLoadsInItsJointsRestPose) {
  GltfBuilder g = quad();
  // Joint 0 at +3 x, bind matrix identity: every vertex moves by +3 x; the skinned node's own
  // transform (100 in y) is ignored, as glTF says.
  const size_t joints = g.accessor(std::vector<uint8_t>{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, 5121, "VEC4", 4);
  const size_t weights = g.accessor(std::vector<float>{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, 5126, "VEC4", 4);
  g.j["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = joints;
  g.j["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = weights;
  g.j["nodes"] = {{{"mesh", 0}, {"skin", 0}, {"translation", {0, 100, 0}}}, {{"translation", {3, 0, 0}}}};
  g.j["skins"] = {{{"joints", {1}}}};
  g.j["scenes"] = {{{"nodes", {0, 1}}}};
  const auto c = corners(load_mesh(g.write("skin.gltf")));
  EXPECT_EQ(c.front(), (std::array<float, 3>{3, 0, 0}));
  EXPECT_EQ(c.back(), (std::array<float, 3>{4, 1, 0}));
}

// A file the plain-glTF pass converts (here: GPU instances of the quad).
GltfBuilder instanced_quad(const std::vector<float>& translations) {
  GltfBuilder g = quad();
  const size_t t = g.accessor(translations, 5126, "VEC3", 3);
  g.j["nodes"] = {{{"mesh", 0}, {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", t}}}}}}}}};
  g.j["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
  return g;
}

// load_mesh's message for `path`, or "" when it loads.
std::string load_error(const std::string& path) {
  try {
    load_mesh(path);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}

// Hostile files the red team and the fuzzer found (issue 28): each is a MeshError naming the file
// and the reason, never a crash, undefined behaviour (the suite runs under UBSan too) or a
// std::out_of_range from our code.
TEST(GltfHostile, AnUnusedViewNamingNoBufferIsRefusedNotRead) {
  for (const json& buffer : {json(1000000), json(-1), json(1e300), json("0")}) {
    GltfBuilder g = instanced_quad({0, 0, 0, 5, 0, 0});
    g.j["bufferViews"].push_back({{"buffer", buffer}, {"byteLength", 4}});  // no accessor reads it
    const std::string path = g.write("unused-view.gltf"), error = load_error(path);
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << buffer << ": " << error;
    EXPECT_NE(error.find("bufferViews[" + std::to_string(g.j["bufferViews"].size() - 1) + "]"), std::string::npos) << error;
  }
  GltfBuilder g = instanced_quad({0, 0, 0, 5, 0, 0});
  g.j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 1u << 30}, {"byteLength", 4}});
  EXPECT_NE(load_error(g.write("far-view.gltf")).find("starts at byte 1073741824"), std::string::npos);
}

// Numbers nlohmann would convert with undefined behaviour (j.value(key, int) of 5e26, found by
// fuzz_gltf in the plain-glTF pass) are MeshErrors naming the field.
TEST(GltfHostile, NumbersBeyondTheirTypeAreRefusedNotConverted) {
  for (const char* field : {"componentType", "scene"}) {
    GltfBuilder g = quad();
    g.j["extensionsUsed"] = {"KHR_mesh_quantization"};
    if (std::string(field) == "scene") g.j["scene"] = -1e300, g.j["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"] = json::object();
    else g.j["accessors"][0]["componentType"] = 5e26;
    const std::string path = g.write("beyond-int.gltf"), error = load_error(path);
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << field << ": " << error;
  }
}

TEST(GltfHostile, NonFiniteInstanceTranslationsAreRefusedAsVertexCoordinatesAre) {
  for (float bad : {std::nanf(""), std::numeric_limits<float>::infinity()}) {
    const std::string path = instanced_quad({0, 0, 0, 5, bad, 0}).write("nan-instance.gltf"), error = load_error(path);
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
    EXPECT_NE(error.find("TRANSLATION of instance 1 is not finite"), std::string::npos) << error;
  }
  EXPECT_EQ(load_error(instanced_quad({0, 0, 0, 5, 0, 0}).write("finite-instance.gltf")), "");
}

// Counts that no bytes of the file stand for are bounded before the allocation (docs/SECURITY.md):
// a meshopt view decoding to 128 MiB from 4 bytes, 2^24 instances of zeros without a bufferView.
TEST(GltfHostile, AllocationsNoBytesStandForAreCappedBeforeTheyHappen) {
  GltfBuilder g = instanced_quad({0, 0, 0, 5, 0, 0});
  g.j["bufferViews"].push_back({{"buffer", 0}, {"byteLength", 4},
                                {"extensions", {{"EXT_meshopt_compression", {{"buffer", 0}, {"byteLength", 4}, {"byteStride", 16},
                                                                             {"count", 1 << 23}, {"mode", "ATTRIBUTES"}}}}}});
  g.j["extensionsUsed"].push_back("EXT_meshopt_compression");
  std::string path = g.write("meshopt-bomb.gltf"), error = load_error(path);
  EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
  EXPECT_NE(error.find("beyond the glTF conversion's cap of 256 MiB"), std::string::npos) << error;
  GltfBuilder d = instanced_quad({0, 0, 0});
  d.j["accessors"].push_back({{"componentType", 5126}, {"count", 1 << 24}, {"type", "VEC3"}});  // no bufferView: zeros
  d.j["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["TRANSLATION"] = d.j["accessors"].size() - 1;
  path = d.write("dataless.gltf"), error = load_error(path);
  EXPECT_NE(error.find("count out of range (no bufferView"), std::string::npos) << error;
}

// Instancing that stands for too much: 2^16 + 1 instances, or 2^22 + faces in all instances
// (the quad's 2 faces x 2^21 + 2 instances would pass the instance cap were it higher).
TEST(GltfHostile, InstancingIsCappedInInstancesAndFaces) {
  GltfBuilder g = instanced_quad({0, 0, 0});
  g.j["accessors"].push_back({{"componentType", 5126}, {"count", (1 << 16) + 1}, {"type", "VEC3"}});  // zeros
  g.j["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["TRANSLATION"] = g.j["accessors"].size() - 1;
  EXPECT_NE(load_error(g.write("many-instances.gltf")).find("65537 instances in the file, more than 2^16"), std::string::npos);
  GltfBuilder big = quad();
  std::vector<float> grid;
  std::vector<uint32_t> indices;
  for (uint32_t i = 0; i < 40000; ++i) grid.insert(grid.end(), {float(i), 0, 0, float(i), 1, 0, float(i) + 1, 0, 0}), indices.insert(indices.end(), {3 * i, 3 * i + 1, 3 * i + 2});
  const size_t pos = big.accessor(grid, 5126, "VEC3", 3), idx = big.accessor(indices, 5125, "SCALAR", 1);
  big.j["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", pos}}}, {"indices", idx}}}}}};
  big.j["accessors"].push_back({{"componentType", 5126}, {"count", 128}, {"type", "VEC3"}});  // 128 instances x 40000 faces
  big.j["nodes"] = {{{"mesh", 0}, {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", big.j["accessors"].size() - 1}}}}}}}}};
  big.j["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
  EXPECT_NE(load_error(big.write("many-faces.gltf")).find("stand for 5120000 faces, more than 2^22"), std::string::npos);
}

// A buffer file is read up to its byteLength: one 8 GiB file (sparse) behind a 72-byte buffer
// loads in a command limited to 2 GB of address space (it was read whole: 4.1 GB).
TEST(GltfHostile, ABufferFileIsReadUpToItsByteLengthOnly) {
  GltfBuilder g = instanced_quad({0, 0, 0, 5, 0, 0});
  const std::string bin_path = GltfBuilder::dir() + "/huge.bin";
  {
    std::ofstream(bin_path, std::ios::binary) << g.bin;
  }
  std::filesystem::resize_file(bin_path, uint64_t(8) << 30);
  g.j["buffers"] = {{{"byteLength", g.bin.size()}, {"uri", "huge.bin"}}};
  const std::string path = GltfBuilder::dir() + "/huge-buffer.gltf";
  std::ofstream(path) << g.j.dump();
  EXPECT_EQ(load_mesh(path).face_count(), 4u);
#if !defined(__SANITIZE_ADDRESS__)  // its shadow memory alone is terabytes of address space
  const auto r = testing::run_cli("stats --tokenizers edgerunner --input " + path, "prlimit --as=2000000000 ");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("1 meshes tokenized"), std::string::npos) << r.output;
#endif
  std::filesystem::remove(bin_path);
}

TEST(GltfHostile, SkinJointsOutOfRangeAreRefusedOrIgnoredWithoutUndefinedBehaviour) {
  GltfBuilder g = quad();
  // Float joint indices (glTF allows only unsigned types; exporters write floats anyway): -1,
  // NaN and 7 name no joint, so those vertices keep their place; vertex 3 follows joint 0.
  const float nan = std::nanf("");
  const size_t joints = g.accessor(std::vector<float>{-1, 0, 0, 0, nan, 0, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0}, 5126, "VEC4", 4);
  const size_t weights = g.accessor(std::vector<float>{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, 5126, "VEC4", 4);
  g.j["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = joints;
  g.j["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = weights;
  g.j["nodes"] = {{{"mesh", 0}, {"skin", 0}}, {{"translation", {3, 0, 0}}}};
  g.j["skins"] = {{{"joints", {1}}}};
  g.j["scenes"] = {{{"nodes", {0, 1}}}};
  const auto c = corners(load_mesh(g.write("float-joints.gltf")));
  EXPECT_EQ(c.front(), (std::array<float, 3>{0, 0, 0})) << "joint -1: not moved";
  EXPECT_EQ(c.back(), (std::array<float, 3>{3, 1, 0})) << "vertex 3 moved by joint 0";
  g.j["skins"] = {{{"joints", {999}}}};
  const std::string path = g.write("joint-999.gltf"), error = load_error(path);
  EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
  EXPECT_NE(error.find("skin joint names node 999 of 2"), std::string::npos) << error;
}

TEST(GltfFeatures, NormalizedIntegerColoursAndTransformedUvsReachTheMesh) {
  GltfBuilder g = quad();
  auto& attributes = g.j["meshes"][0]["primitives"][0]["attributes"];
  attributes["COLOR_0"] = g.accessor(std::vector<uint8_t>{255, 0, 0, 255, 255, 0, 0, 255, 255, 0, 0, 255, 255, 0, 0, 255}, 5121, "VEC4", 4, true);
  attributes["TEXCOORD_0"] = g.accessor(std::vector<uint16_t>{0, 0, 65535, 0, 65535, 65535, 0, 65535}, 5123, "VEC2", 2, true);
  const double pi = std::acos(-1.0);
  const json transform = {{"offset", {0.5, 0.25}}, {"rotation", pi / 2}, {"scale", {2, 1}}};
  json material;
  material["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}, {"extensions", {{"KHR_texture_transform", transform}}}};
  g.j["materials"] = json::array({material});
  g.j["textures"] = {{{"source", 0}}};
  g.j["images"] = {{{"uri", "none.png"}}};
  g.j["meshes"][0]["primitives"][0]["material"] = 0;
  g.j["extensionsUsed"] = {"KHR_texture_transform", "KHR_materials_emissive_strength"};
  const Mesh m = load_mesh(g.write("colours-uvs.gltf"));
  ASSERT_EQ(m.colors.size(), 4 * m.vertex_count());
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    EXPECT_FLOAT_EQ(m.colors[4 * v], 1.0f);
    EXPECT_FLOAT_EQ(m.colors[4 * v + 1], 0.0f);
  }
  // (u, v) = (1, 0): scaled (2, 0), rotated by 90 degrees as (c u + s v, -s u + c v) = (0, -2),
  // offset (0.5, -1.75); assimp stores v flipped (1 - v).
  ASSERT_EQ(m.uvs.size(), 2 * m.vertex_count());
  bool found = false;
  for (size_t v = 0; v < m.vertex_count(); ++v)
    if (m.positions[3 * v] == 1 && m.positions[3 * v + 1] == 0) {
      EXPECT_NEAR(m.uvs[2 * v], 0.5, 1e-6);
      EXPECT_NEAR(m.uvs[2 * v + 1], 1 - -1.75, 1e-6);
      found = true;
    }
  EXPECT_TRUE(found);
  EXPECT_NE(std::find(m.notes.begin(), m.notes.end(), "KHR_materials_emissive_strength ignored (affects shading only)"), m.notes.end())
      << ::testing::PrintToString(m.notes);
}

// Albedo views of a file, 64 px, the views that see a quad in the render frame's XZ plane.
std::vector<uint8_t> albedo_views(const std::string& path) {
  std::vector<std::string> warnings;
  const render::ObjectScene scene(render::to_render_frame(load_mesh(path)), &warnings);
  EXPECT_TRUE(warnings.empty()) << path << ": " << ::testing::PrintToString(warnings);
  render::ViewLayoutOptions layout;
  layout.resolution = 64;
  std::vector<uint8_t> out;
  for (const render::Camera& c : render::make_view_cameras(render::parse_views("12-23"), "quad", layout)) {
    const render::ViewImages v = scene.render(c, {});
    out.insert(out.end(), v.albedo.begin(), v.albedo.end());
  }
  return out;
}

double mean_difference(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  EXPECT_EQ(a.size(), b.size());
  double sum = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) sum += std::abs(int(a[i]) - int(b[i]));
  return sum / double(std::max<size_t>(a.size(), 1));
}

// The same textured quad written plainly and with what the web tools write instead: UVs under
// a rotated, scaled, offset KHR_texture_transform; a spec-gloss material; normalized 8-bit
// vertex colours. The renderer sees the same albedo (within 1/255 mean).
TEST(GltfFeatures, TransformedUvsSpecGlossAndIntegerColoursRenderLikePlainOnes) {
  std::vector<uint8_t> texels(8 * 8 * 4);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      uint8_t* t = &texels[4 * (8 * y + x)];
      t[0] = uint8_t(32 * x), t[1] = uint8_t(32 * y), t[2] = uint8_t((x + y) % 2 ? 255 : 0), t[3] = 255;
    }
  render::write_png(GltfBuilder::dir() + "/checker.png", 8, 8, texels);
  const double pi = std::acos(-1.0);
  const json transform = {{"offset", {0.25, 0.5}}, {"rotation", pi / 6}, {"scale", {0.5, 0.75}}};
  const std::vector<float> uv = {0, 0, 1, 0, 1, 1, 0, 1};
  std::vector<float> baked = uv;  // scale, rotate as (c u + s v, -s u + c v), offset
  for (size_t i = 0; i < uv.size(); i += 2) {
    const double u = uv[i] * 0.5, v = uv[i + 1] * 0.75, c = std::cos(pi / 6), s = std::sin(pi / 6);
    baked[i] = float(c * u + s * v + 0.25), baked[i + 1] = float(-s * u + c * v + 0.5);
  }
  auto textured_quad = [&](const std::vector<float>& uvs, const json& material, bool byte_colours) {
    GltfBuilder g = quad();
    auto& attributes = g.j["meshes"][0]["primitives"][0]["attributes"];
    attributes["TEXCOORD_0"] = g.accessor(uvs, 5126, "VEC2", 2);
    if (byte_colours) attributes["COLOR_0"] = g.accessor(std::vector<uint8_t>{255, 128, 64, 255, 255, 128, 64, 255, 255, 128, 64, 255, 255, 128, 64, 255}, 5121, "VEC4", 4, true);
    else attributes["COLOR_0"] = g.accessor(std::vector<float>{1, 128 / 255.f, 64 / 255.f, 1, 1, 128 / 255.f, 64 / 255.f, 1, 1, 128 / 255.f, 64 / 255.f, 1, 1, 128 / 255.f, 64 / 255.f, 1}, 5126, "VEC4", 4);
    g.j["meshes"][0]["primitives"][0]["material"] = 0;
    g.j["materials"] = json::array({material});
    g.j["textures"] = {{{"source", 0}}};
    g.j["images"] = {{{"uri", "checker.png"}}};
    g.j["extensionsUsed"] = {"KHR_texture_transform", "KHR_materials_pbrSpecularGlossiness"};
    return g;
  };
  json plain_material, transformed_material, spec_gloss;
  plain_material["pbrMetallicRoughness"] = {{"baseColorFactor", {0.9, 0.8, 0.7, 1}}, {"baseColorTexture", {{"index", 0}}}};
  transformed_material["pbrMetallicRoughness"] = {{"baseColorFactor", {0.9, 0.8, 0.7, 1}},
                                                 {"baseColorTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", transform}}}}}};
  spec_gloss["extensions"]["KHR_materials_pbrSpecularGlossiness"] = {{"diffuseFactor", {0.9, 0.8, 0.7, 1}}, {"diffuseTexture", {{"index", 0}}}};
  const auto plain = albedo_views(textured_quad(baked, plain_material, false).write("plain.gltf"));
  size_t covered = 0;
  for (size_t i = 3; i < plain.size(); i += 4) covered += plain[i] == 255;
  ASSERT_GT(covered, 2000u) << "the quad is in view";
  EXPECT_LE(mean_difference(plain, albedo_views(textured_quad(uv, transformed_material, false).write("transformed.gltf"))), 1.0);
  EXPECT_LE(mean_difference(albedo_views(textured_quad(uv, plain_material, false).write("untransformed.gltf")),
                            albedo_views(textured_quad(uv, spec_gloss, false).write("spec-gloss-textured.gltf"))), 1.0);
  EXPECT_LE(mean_difference(plain, albedo_views(textured_quad(baked, plain_material, true).write("byte-colours.gltf"))), 1.0);
  EXPECT_GT(mean_difference(plain, albedo_views(textured_quad(uv, plain_material, false).write("untransformed2.gltf"))), 3.0)
      << "the transform changes the picture (the comparisons above can fail)";
}

TEST(GltfFeatures, SpecularGlossinessDiffuseIsTheBaseColour) {
  GltfBuilder g = quad();
  json material;
  material["extensions"]["KHR_materials_pbrSpecularGlossiness"]["diffuseFactor"] = {0.25, 0.5, 0.75, 1};
  g.j["materials"] = json::array({material});
  g.j["meshes"][0]["primitives"][0]["material"] = 0;
  g.j["extensionsUsed"] = {"KHR_materials_pbrSpecularGlossiness"};
  const Mesh m = load_mesh(g.write("spec-gloss.gltf"));
  ASSERT_FALSE(m.face_material.empty());
  const Material& used = m.materials.at(m.face_material[0]);
  EXPECT_FLOAT_EQ(used.base_color[0], 0.25f);
  EXPECT_FLOAT_EQ(used.base_color[2], 0.75f);
}

// The studio shading's material: glTF's factors, their defaults (1, 1) where left out.
TEST(GltfFeatures, MetallicAndRoughnessFactorsAreKept) {
  GltfBuilder g = quad();
  json given, left_out;
  given["pbrMetallicRoughness"] = {{"baseColorFactor", {0.5, 0.5, 0.5, 1}}, {"metallicFactor", 0.25}, {"roughnessFactor", 0.75}};
  left_out["pbrMetallicRoughness"] = {{"baseColorFactor", {0.5, 0.5, 0.5, 1}}};
  for (const auto& [material, metallic, roughness] : {std::tuple{given, 0.25f, 0.75f}, std::tuple{left_out, 1.0f, 1.0f}}) {
    g.j["materials"] = json::array({material});
    g.j["meshes"][0]["primitives"][0]["material"] = 0;
    const std::string path = g.write("metal-rough.gltf");
    IsolationOptions isolation;  // render loads in a helper process: the factors cross its socket
    isolation.worker_command = {(std::filesystem::path(EDGEBENCH_CLI).parent_path() / "edgebench-load-worker").string()};
    for (const Mesh& m : {load_mesh(path), MeshLoader(isolation).load(path)}) {
      ASSERT_FALSE(m.face_material.empty());
      EXPECT_FLOAT_EQ(m.materials.at(m.face_material[0]).metallic, metallic);
      EXPECT_FLOAT_EQ(m.materials.at(m.face_material[0]).roughness, roughness);
    }
  }
  // An OBJ has no such factors: Blender's Principled defaults.
  const std::string dir = GltfBuilder::dir();
  std::ofstream(dir + "/plain.mtl") << "newmtl red\nKd 1 0 0\n";
  std::ofstream(dir + "/plain.obj") << "mtllib plain.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";
  const Mesh obj = load_mesh(dir + "/plain.obj");
  ASSERT_FALSE(obj.face_material.empty());
  EXPECT_EQ(obj.materials.at(obj.face_material[0]).metallic, 0.0f);
  EXPECT_EQ(obj.materials.at(obj.face_material[0]).roughness, 0.5f);
}

TEST(GltfFeatures, UnsupportedRequiredExtensionFailsByName) {
  GltfBuilder g = quad();
  g.j["extensionsUsed"] = g.j["extensionsRequired"] = {"EXT_made_up_geometry"};
  try {
    load_mesh(g.write("made-up.gltf"));
    FAIL() << "loaded a file that requires an unknown extension";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("uses EXT_made_up_geometry, not supported"), std::string::npos) << e.what();
  }
}

// Meshopt views that break the extension's rules (a stride that is not a multiple of 4, a
// TRIANGLES count that is not whole triangles, bytes that do not decode) fail the input with
// a reason; libmeshoptimizer's own asserts never see them.
TEST(GltfFeatures, MalformedMeshoptViewsAreRefusedWithAReason) {
  for (const json& bad : {json{{"byteStride", 6}, {"count", 1}, {"mode", "ATTRIBUTES"}},
                          json{{"byteStride", 2}, {"count", 4}, {"mode", "TRIANGLES"}},
                          json{{"byteStride", 12}, {"count", 3}, {"mode", "ATTRIBUTES"}}}) {
    GltfBuilder g = quad();
    json ext = bad;
    ext["buffer"] = 0, ext["byteOffset"] = 0, ext["byteLength"] = 16;
    g.j["bufferViews"][0]["extensions"]["EXT_meshopt_compression"] = ext;
    g.j["extensionsUsed"] = g.j["extensionsRequired"] = {"EXT_meshopt_compression"};
    try {
      load_mesh(g.write("bad-meshopt.gltf"));
      ADD_FAILURE() << bad.dump() << " was read";
    } catch (const MeshError& e) {
      EXPECT_NE(std::string(e.what()).find("EXT_meshopt_compression"), std::string::npos) << e.what();
    }
  }
}

TEST(GltfFeatures, QuantizedPositionsWithTheirDequantizingNodeTransform) {
  // KHR_mesh_quantization as gltfpack writes it: unnormalized uint16 positions, a node scale
  // and offset that map them back.
  GltfBuilder g;
  // x, y, z and a padding component: vertex elements are 4-byte aligned, byteStride 8
  const size_t pos = g.accessor(std::vector<uint16_t>{0, 0, 0, 0, 0, 1000, 0, 0, 1000, 0, 0, 0}, 5123, "VEC3", 4);
  g.j["bufferViews"][0]["byteStride"] = 8;
  g.j["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", pos}}}}}}}};
  g.j["nodes"] = {{{"mesh", 0}, {"scale", {0.001, 0.001, 0.001}}, {"translation", {-1, 0, 0}}}};
  g.j["scenes"] = {{{"nodes", {0}}}};
  g.j["extensionsUsed"] = g.j["extensionsRequired"] = {"KHR_mesh_quantization"};
  const auto c = corners(load_mesh(g.write("quantized.gltf")));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.front(), (std::array<float, 3>{-1, 0, 0}));
  EXPECT_NEAR(c.back()[0], 0.0, 1e-6);
}

}  // namespace
}  // namespace edgebench
