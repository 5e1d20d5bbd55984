// Loading, writing, cleaning, normalization and quantization.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "edgebench/core/clean.h"
#include "edgebench/load/load.h"
#include "edgebench/core/npy.h"
#include "edgebench/core/quantize.h"
#include "edgebench/core/text_file.h"
#include "edgebench/load/write.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "cli_runner.h"
#include "test_meshes.h"

namespace edgebench {
namespace {
namespace fs = std::filesystem;

std::string tmp(const std::string& name) {
  fs::create_directories(EDGEBENCH_TEST_TMP);
  return std::string(EDGEBENCH_TEST_TMP) + "/core_" + name;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string base64(const std::string& bytes) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= uint8_t(bytes[i + 2]);
    out += a[v >> 18 & 63];
    out += a[v >> 12 & 63];
    out += i + 1 < bytes.size() ? a[v >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? a[v & 63] : '=';
  }
  return out;
}

// A glTF with a two-level node hierarchy: parent translates by (10, 0, 0), child scales by 2.
// One file per test: ctest runs tests as parallel processes.
std::string write_hierarchy_gltf(const std::string& name) {
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint16_t idx[4] = {0, 1, 2, 0};
  std::string buffer(reinterpret_cast<const char*>(p), sizeof p);
  buffer.append(reinterpret_cast<const char*>(idx), sizeof idx);
  const std::string json = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
 "nodes":[{"translation":[10,0,0],"children":[1]},{"scale":[2,2,2],"mesh":0}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
 "buffers":[{"byteLength":44,"uri":"data:application/octet-stream;base64,)" + base64(buffer) + R"("}],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
              {"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";
  const std::string path = tmp(name);
  write_text(path, json);
  return path;
}

void expect_hierarchy_applied(const Mesh& m) {
  ASSERT_EQ(m.face_count(), 1u);
  ASSERT_EQ(m.vertex_count(), 3u);
  const float want[9] = {10, 0, 0, 12, 0, 0, 10, 2, 0};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(m.positions[i], want[i], 1e-6) << i;
}

// glTF extensions edgebench converts (gltf_plain.cpp) load whether declared used or required;
// a required extension it cannot read is refused by name, never read as wrong geometry
// (issue 15; tests/test_gltf_variants.cpp has the files the tools write).
// A full disk reads as one (/dev/full: every write is ENOSPC), naming the file: libstdc++'s
// copy_file said "Input/output error" when merge copied a shard onto a full tmpfs.
TEST(TextFile, AFullDiskIsSaidSoNamingTheFile) {
  const std::string from = testing::process_scratch("full-disk") + "/from.bin";
  write_file_atomically(from, std::string(3 << 20, 'x'));
  EXPECT_EQ(read_whole_file(from).size(), size_t(3) << 20);
  try {
    copy_file_exactly(from, "/dev/full");
    ADD_FAILURE() << "copied onto /dev/full";
  } catch (const MeshError& e) {
    EXPECT_STREQ(e.what(), "/dev/full: cannot write: No space left on device");
  }
  copy_file_exactly(from, from + ".copy");
  EXPECT_EQ(read_whole_file(from + ".copy"), read_whole_file(from));
}

TEST(Load, GltfRequiredExtensionsAreReadOrRefusedByName) {
  const std::string triangle = R"("scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
      "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
      "buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
      "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36}],
      "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}]})";
  auto load_with = [&](const std::string& extensions) {
    const std::string path = tmp("ext.gltf");
    write_text(path, R"({"asset":{"version":"2.0"},)" + extensions + triangle);
    return load_mesh(path);
  };
  EXPECT_EQ(load_with("").face_count(), 1u);
  EXPECT_EQ(load_with(R"("extensionsUsed":["KHR_materials_unlit","KHR_texture_transform"],)").face_count(), 1u);
  for (const char* ext : {"KHR_mesh_quantization", "EXT_meshopt_compression", "EXT_mesh_gpu_instancing"})
    EXPECT_EQ(load_with(std::string(R"("extensionsUsed":[")") + ext + R"("],"extensionsRequired":[")" + ext + R"("],)").face_count(), 1u)
        << ext;
  for (const char* ext : {"VENDOR_magic", "KHR_texture_basisu"}) {
    try {
      load_with(std::string(R"("extensionsUsed":[")") + ext + R"("],"extensionsRequired":[")" + ext + R"("],)");
      ADD_FAILURE() << ext << ": a required extension edgebench cannot read was read";
    } catch (const MeshError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("uses ") + ext + ", not supported"), std::string::npos) << e.what();
    }
  }
}

TEST(Load, GltfBuffersOutsideTheFolderAreRefused) {
  const std::string outside = std::string(EDGEBENCH_TEST_TMP) + "/secret.bin";
  write_text(outside, std::string(44, '\0'));
  fs::create_directories(tmp("jail"));
  for (const std::string& uri : std::vector<std::string>{"../../secret.bin", outside}) {
    const std::string path = tmp("jail/escape.gltf");
    write_text(path, R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
      "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
      "buffers":[{"byteLength":36,"uri":")" + uri + R"("}],
      "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36}],
      "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[0,0,0]}]})");
    try {
      load_mesh(path);
      ADD_FAILURE() << uri << " was read";
    } catch (const MeshError& e) {
      // The buffer holds valid data, so a failed import means it was not read. assimp resolves
      // an absolute URI inside the folder itself; a ../ URI reaches our guard.
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
      if (uri[0] == '.') {
        EXPECT_NE(what.find("outside its folder"), std::string::npos) << what;
      }
    }
  }
}

// A triangle whose buffer lives at `uri`, relative to the glTF's folder.
std::string write_triangle_gltf(const std::string& path, const std::string& uri) {
  write_text(path, R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
    "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
    "buffers":[{"byteLength":36,"uri":")" + uri + R"("}],
    "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}]})");
  return path;
}

std::string triangle_buffer() {
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  return std::string(reinterpret_cast<const char*>(xyz), sizeof xyz);
}

// The guard checks symlinks below the folder: one that leads out is refused, one that stays
// inside is followed.
TEST(Load, SymlinksInsideTheFolderAreResolved) {
  const std::string outside = tmp("outside-data");
  const std::string jail = tmp("symlink-jail");
  fs::remove_all(jail);
  fs::create_directories(outside);
  fs::create_directories(jail + "/data");
  write_text(outside + "/tri.bin", triangle_buffer());
  write_text(jail + "/data/tri.bin", triangle_buffer());
  fs::create_directory_symlink(fs::absolute(outside), jail + "/out");
  fs::create_directory_symlink("data", jail + "/in");

  // "out/../x" is jail/x lexically, but the kernel resolves ".." after the symlink: the file
  // next to outside-data.
  write_text(fs::path(outside).parent_path().string() + "/core_escape_tri.bin", triangle_buffer());
  EXPECT_EQ(load_mesh(write_triangle_gltf(jail + "/inside.gltf", "in/tri.bin")).face_count(), 1u);
  EXPECT_EQ(load_mesh(write_triangle_gltf(jail + "/dotdot.gltf", "in/../data/tri.bin")).face_count(), 1u);
  for (const std::string uri : {"out/tri.bin", "out/../core_escape_tri.bin"}) {
    try {
      load_mesh(write_triangle_gltf(jail + "/escape.gltf", uri));
      ADD_FAILURE() << uri << ": a buffer behind a symlink out of the folder was read";
    } catch (const MeshError& e) {
      EXPECT_NE(std::string(e.what()).find("outside its folder: "), std::string::npos) << uri << ": " << e.what();
    }
  }
}

TEST(Load, GltfNodeTransformsAreApplied) { expect_hierarchy_applied(load_mesh(write_hierarchy_gltf("hierarchy.gltf"))); }

TEST(Load, GlbFromAssimpExportKeepsTheHierarchy) {
  const std::string glb = tmp("hierarchy.glb");
  fs::remove(glb);
  const std::string cmd = "assimp export '" + write_hierarchy_gltf("hierarchy_for_glb.gltf") + "' '" + glb + "' > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "needs assimp-utils (scripts/install-deps.sh)";
  expect_hierarchy_applied(load_mesh(glb));
}

TEST(Load, ObjPolygonsAreTriangulatedAndPointsAndLinesDropped) {
  const std::string path = tmp("mixed.obj");
  write_text(path, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 5 5 5\nf 1 2 3 4\nl 1 5\np 5\n");
  const Mesh m = load_mesh(path);
  EXPECT_EQ(m.face_count(), 2u);
  for (uint32_t v : m.faces) EXPECT_LT(m.positions[3 * v], 2.0f) << "the point/line vertex is not in a face";
}

TEST(Load, ErrorsNameTheFileAndTheReason) {
  auto message = [](const std::string& path) {
    try {
      load_mesh(path);
    } catch (const MeshError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string missing = tmp("missing.obj");
  EXPECT_EQ(message(missing), missing + ": no such file");
  const std::string unsupported = tmp("notes.xyzw");
  write_text(unsupported, "hello");
  EXPECT_EQ(message(unsupported), unsupported + ": unsupported format");
  const std::string garbage = tmp("garbage.ply");
  write_text(garbage, std::string("\x01\x02garbage\xff\xfe", 11));
  EXPECT_EQ(message(garbage).rfind(garbage + ": ", 0), 0u) << message(garbage);
  const std::string lines = tmp("lines.obj");
  write_text(lines, "v 0 0 0\nv 1 0 0\nl 1 2\n");
  EXPECT_NE(message(lines).find(lines + ":"), std::string::npos) << message(lines);
}

TEST(Write, ObjAndPlyRoundTripThroughTheLoader) {
  Mesh cube = testing::unit_cube();
  for (const std::string ext : {".obj", ".ply"}) {
    const std::string path = tmp("cube" + ext);
    write_mesh(path, cube);
    Mesh back = load_mesh(path);
    clean_mesh(back);
    ASSERT_EQ(back.face_count(), 12u) << ext;
    ASSERT_EQ(back.vertex_count(), 8u) << ext;
    EXPECT_TRUE(same_triangles(prepare_mesh(back).quantized, prepare_mesh(cube).quantized, true)) << ext;
  }
  EXPECT_THROW(write_mesh(tmp("cube.stl"), cube), MeshError);
  EXPECT_THROW(write_mesh("/nonexistent-dir/x.obj", cube), MeshError);
}

TEST(Clean, WeldMergesIdenticalPositionsIncludingSignedZero) {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, -0.0f, 0, 0, 1, 0, 0, 1, 1, 0};
  m.faces = {0, 1, 2, 3, 4, 5};
  EXPECT_EQ(weld_positions(m), 2u);
  EXPECT_EQ(m.vertex_count(), 4u);
  EXPECT_EQ(m.faces, (std::vector<uint32_t>{0, 1, 2, 0, 1, 3}));
}

TEST(Clean, RemovesDegenerateDuplicateAndUnreferenced) {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 9, 9, 9};
  m.faces = {0, 1, 2, 0, 0, 1, 2, 1, 0, 1, 2, 0};  // good, degenerate, reversed duplicate, rotated duplicate
  const CleanReport r = remove_bad_elements(m);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(r.duplicate_faces, 2u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_EQ(m.faces, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(m.vertex_count(), 3u);
}

TEST(Clean, ValidateRejectsNaNAndOutOfRangeIndices) {
  Mesh m = testing::unit_cube();
  m.positions[4] = std::nanf("");
  EXPECT_THROW(validate_mesh(m), MeshError);
  m = testing::unit_cube();
  m.faces[5] = 8;
  EXPECT_THROW(validate_mesh(m), MeshError);
  EXPECT_THROW(prepare_mesh(m), MeshError);
}

TEST(Quantize, FollowsTheSpecFormula) {
  EXPECT_EQ(quantize_coordinate(-1.0f, 512), 0);
  EXPECT_EQ(quantize_coordinate(0.0f, 512), 256);
  EXPECT_EQ(quantize_coordinate(1.0f, 512), 511);  // upper clamp
  EXPECT_EQ(quantize_coordinate(0.95f, 512), 499);
  EXPECT_EQ(quantize_coordinate(-0.95f, 512), 12);
  EXPECT_EQ(quantize_coordinate(-0.999f, 512), 0);  // truncation, not rounding
  EXPECT_THROW(quantize_coordinate(-1.01f, 512), MeshError);
  EXPECT_THROW(quantize_coordinate(std::nanf(""), 512), MeshError);
  EXPECT_FLOAT_EQ(dequantize_coordinate(0, 512), (0.5f / 512) * 2 - 1);
}

TEST(Quantize, NormalizeCentresAndScalesTheLongestSide) {
  Mesh m;
  m.positions = {2, 10, 0, 6, 10, 1, 2, 12, 0};
  m.faces = {0, 1, 2};
  const Normalization n = normalize_mesh(m, 0.95);
  EXPECT_DOUBLE_EQ(n.center[0], 4);
  EXPECT_DOUBLE_EQ(n.scale, 2 * 0.95 / 4);
  EXPECT_FLOAT_EQ(m.positions[0], -0.95f);
  EXPECT_FLOAT_EQ(m.positions[3], 0.95f);
}

TEST(Quantize, CollapsedFacesAreDroppedAndCounted) {
  Mesh m;
  // A big triangle and a sliver whose corners share one bin.
  m.positions = {-1, -1, 0, 1, -1, 0, 0, 1, 0, 0.5f, 0.5f, 0.5f, 0.5001f, 0.5f, 0.5f, 0.5f, 0.5001f, 0.5f};
  m.faces = {0, 1, 2, 3, 4, 5};
  CleanReport r;
  const QuantizedMesh q = quantize_mesh(m, 512, &r);
  EXPECT_EQ(q.face_count(), 1u);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(q.vertex_count(), 3u);
}

TEST(Npy, Int16RoundTrip) {
  const std::vector<int16_t> v = {1, 5, 300, -2, 517};
  const auto back = parse_npy_integers(npy_bytes_int16(v), "x.npy");
  ASSERT_EQ(back.size(), v.size());
  for (size_t i = 0; i < v.size(); ++i) EXPECT_EQ(back[i], v[i]);
  const std::string bytes = npy_bytes_int16(v);
  EXPECT_EQ((bytes.size() - v.size() * 2) % 64, 0u) << "header padded to 64 bytes";
  EXPECT_THROW(parse_npy_integers("garbage", "x.npy"), MeshError);
  EXPECT_THROW(parse_npy_integers(bytes.substr(0, bytes.size() - 3), "x.npy"), MeshError);
}

}  // namespace
}  // namespace edgebench
