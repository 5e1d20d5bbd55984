// The shard (tar) reader on arbitrary bytes.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "edgebench/core/mesh.h"
#include "edgebench/prep/shard.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path =
      std::filesystem::temp_directory_path() / ("edgebench-fuzz-shard-" + std::to_string(getpid()) + ".tar");
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    edgebench::read_shard(path, 1 << 20);
  } catch (const edgebench::MeshError&) {
  }
  return 0;
}
