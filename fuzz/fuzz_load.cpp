// Mesh loading of every format: the first byte picks the extension, the rest is the file.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "edgebench/core/load.h"
#include "edgebench/core/quantize.h"

namespace {
const char* const kExtensions[] = {".obj", ".ply", ".off", ".stl", ".glb", ".gltf", ".3ds",
                                   ".ac",  ".b3d", ".ase", ".dae", ".fbx", ".x"};
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const std::string dir = [] {
    std::string d = std::filesystem::temp_directory_path() / ("edgebench-fuzz-load-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::string path = dir + "/input" + kExtensions[data[0] % (sizeof kExtensions / sizeof *kExtensions)];
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  try {
    edgebench::Mesh m = edgebench::load_mesh(path);
    if (m.face_count() < 100000) edgebench::prepare_mesh(std::move(m));
  } catch (const edgebench::MeshError&) {
  }
  std::filesystem::remove(path);
  return 0;
}
