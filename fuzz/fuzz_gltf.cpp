// The glTF reader alone, without assimp: the structure check, the plain-glTF conversion
// (quantization, meshopt, instancing, skins, texture transforms) and its GLB writer; the
// written GLB is checked again, as the loader would read it. The first byte picks .glb or
// .gltf; any exception but MeshError (the reader's refusal) is a finding.
#include <cstdint>
#include <filesystem>
#include <string>

#include "edgebench/core/mesh.h"
#include "fuzz_support.h"
#include "load_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string ext = data[0] & 1 ? ".gltf" : ".glb";
  const std::string path = edgebench::fuzz::write_input_file(data + 1, size - 1, "input" + ext);
  try {
    if (const auto file = edgebench::check_gltf_structure(path, ext))
      if (const auto plain = edgebench::plain_gltf(path, *file)) {
        const std::string again = edgebench::fuzz::write_input_file(reinterpret_cast<const uint8_t*>(plain->glb.data()),
                                                                    plain->glb.size(), "plain.glb");
        edgebench::check_gltf_structure(again, ".glb");
      }
  } catch (const edgebench::MeshError&) {
  }
  std::filesystem::remove(path);
  return 0;
}
