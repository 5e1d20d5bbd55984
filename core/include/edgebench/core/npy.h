// NumPy .npy files (format 1.0, little-endian, C order): what a Python trainer reads with
// numpy.load. Only the dtypes the suite writes or reads.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace edgebench {

// Serialized bytes of a 1-D int16 array, or a rows x cols float32 array.
std::string npy_bytes_int16(const std::vector<int16_t>& values);
std::string npy_bytes_float32(const std::vector<float>& values, size_t rows, size_t cols);

// Reads a 1-D (or N x 1) integer array of dtype int16, int32 or int64 into int64 values.
// Throws MeshError naming the file for anything else.
std::vector<int64_t> read_npy_integers(const std::string& path);
std::vector<int64_t> parse_npy_integers(const std::string& bytes, const std::string& name);

}  // namespace edgebench
