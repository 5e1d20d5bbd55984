// What several fuzz targets share.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace edgebench::fuzz {

// Writes the input to `name` in a folder of this process's own, for readers that take a path
// (the extension of `name` picks the reader). Returns the path.
inline std::string write_input_file(const uint8_t* data, size_t size, const std::string& name) {
  static const std::string dir = [] {
    const std::string d = std::filesystem::temp_directory_path() / ("edgebench-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::string path = dir + "/" + name;
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

}  // namespace edgebench::fuzz
