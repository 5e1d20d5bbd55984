// Token files: .npy parsing, and JSON token files through the reader.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "edgebench/core/npy.h"
#include "edgebench/tokenizer/token_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    edgebench::parse_npy_integers(bytes, "fuzz.npy");
  } catch (const edgebench::MeshError&) {
  }
  static const std::string path =
      std::filesystem::temp_directory_path() / ("edgebench-fuzz-tokens-" + std::to_string(getpid()) + ".json");
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    edgebench::TokenFile t = edgebench::read_token_file(path, std::nullopt);
    edgebench::detokenize(t.tokenizer, t.tokens, t.bins);
  } catch (const edgebench::MeshError&) {
  }
  return 0;
}
