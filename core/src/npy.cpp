#include "edgebench/core/npy.h"

#include <bit>
#include <cstring>
#include <sstream>

#include "edgebench/core/mesh.h"
#include "edgebench/core/text_file.h"

namespace edgebench {
namespace {

static_assert(std::endian::native == std::endian::little, "npy writer assumes a little-endian host");

std::string header(const std::string& descr, const std::string& shape) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  // Magic (6) + version (2) + length (2) + dict + padding + '\n' is a multiple of 64.
  size_t total = 10 + dict.size() + 1;
  dict.append((64 - total % 64) % 64, ' ');
  dict += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  const uint16_t len = uint16_t(dict.size());
  out.append(reinterpret_cast<const char*>(&len), 2);
  return out + dict;
}

}  // namespace

std::string npy_bytes_int16(const std::vector<int16_t>& values) {
  std::string shape = "(";  // appended, not "(" + ...: GCC 12's -Wrestrict misreads that insert
  shape += std::to_string(values.size()) + ",)";
  std::string out = header("<i2", shape);
  out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(int16_t));
  return out;
}

std::string npy_bytes_float32(const std::vector<float>& values, size_t rows, size_t cols) {
  std::string shape = "(";
  shape += std::to_string(rows) + ", " + std::to_string(cols) + ")";
  std::string out = header("<f4", shape);
  out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  return out;
}

std::vector<int64_t> parse_npy_integers(const std::string& bytes, const std::string& name) {
  auto fail = [&](const std::string& why) { return MeshError(name + ": not a readable .npy token file: " + why); };
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) throw fail("bad magic");
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = uint8_t(bytes[8]) | size_t(uint8_t(bytes[9])) << 8;
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw fail("truncated header");
    for (int i = 0; i < 4; ++i) header_len |= size_t(uint8_t(bytes[8 + i])) << (8 * i);
    offset = 12;
  } else {
    throw fail("unsupported version " + std::to_string(major));
  }
  if (offset + header_len > bytes.size()) throw fail("truncated header");
  const std::string dict = bytes.substr(offset, header_len);
  size_t width = 0;
  if (dict.find("'<i2'") != std::string::npos) width = 2;
  else if (dict.find("'<i4'") != std::string::npos) width = 4;
  else if (dict.find("'<i8'") != std::string::npos) width = 8;
  else throw fail("dtype must be little-endian int16, int32 or int64");
  if (dict.find("'fortran_order': True") != std::string::npos) throw fail("Fortran order is not supported");
  const size_t lp = dict.find("'shape': ("), rp = dict.find(')', lp == std::string::npos ? 0 : lp);
  if (lp == std::string::npos || rp == std::string::npos) throw fail("no shape");
  std::string shape = dict.substr(lp + 10, rp - lp - 10);
  size_t count = 1, dims = 0;
  std::stringstream ss(shape);
  for (std::string part; std::getline(ss, part, ',');) {
    if (part.find_first_not_of(' ') == std::string::npos) continue;
    try {
      size_t d = std::stoull(part);
      if (dims > 0 && d != 1) throw fail("expected a 1-D array, got shape (" + shape + ")");
      if (dims == 0) count = d;
      ++dims;
    } catch (const std::logic_error&) {
      throw fail("bad shape (" + shape + ")");
    }
  }
  if (dims == 0) throw fail("expected a 1-D array, got a scalar");
  const size_t data = offset + header_len;
  if (count > (bytes.size() - data) / width) throw fail("data shorter than its shape says");
  std::vector<int64_t> out(count);
  for (size_t i = 0; i < count; ++i) {
    const char* p = bytes.data() + data + i * width;
    if (width == 2) { int16_t v; std::memcpy(&v, p, 2); out[i] = v; }
    else if (width == 4) { int32_t v; std::memcpy(&v, p, 4); out[i] = v; }
    else { int64_t v; std::memcpy(&v, p, 8); out[i] = v; }
  }
  return out;
}

std::vector<int64_t> read_npy_integers(const std::string& path) {
  return parse_npy_integers(read_whole_file(path), path);
}

}  // namespace edgebench
