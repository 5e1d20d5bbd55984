// Mesh loading of every format: the first byte picks the extension, the rest is the file.
#include <cstdint>
#include <filesystem>
#include <string>

#include "edgebench/load/load.h"
#include "edgebench/core/quantize.h"
#include "fuzz_support.h"

namespace {
const char* const kExtensions[] = {".obj", ".ply", ".off", ".stl", ".glb", ".gltf", ".3ds",
                                   ".ac",  ".b3d", ".ase", ".dae", ".fbx", ".x"};
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string path = edgebench::fuzz::write_input_file(
      data + 1, size - 1, std::string("input") + kExtensions[data[0] % (sizeof kExtensions / sizeof *kExtensions)]);
  try {
    edgebench::Mesh m = edgebench::load_mesh(path);
    if (m.face_count() < 100000) edgebench::prepare_mesh(std::move(m));
  } catch (const edgebench::MeshError&) {
  }
  std::filesystem::remove(path);
  return 0;
}
