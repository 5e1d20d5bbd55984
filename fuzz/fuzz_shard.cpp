// The shard (tar) reader on arbitrary bytes.
#include <cstdint>
#include <string>

#include "edgebench/core/mesh.h"
#include "edgebench/batch/tar_file.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = edgebench::fuzz::write_input_file(data, size, "input.tar");
  try {
    edgebench::read_shard(path, 1 << 20);
  } catch (const edgebench::MeshError&) {
  }
  return 0;
}
