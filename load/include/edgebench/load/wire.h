// A tiny binary format for what crosses the socket to a loader helper: plain values, strings
// and vectors of plain values, native endianness (both ends are the same build). Reading
// checks every length against the bytes left and throws std::runtime_error when short.
#pragma once
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace edgebench::wire {

struct Writer {
  std::string bytes;
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const std::string& s) { put(uint64_t(s.size())), bytes.append(s); }
  template <class T>
  void put(const std::vector<T>& v) {
    put(uint64_t(v.size()));
    if (!v.empty()) bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

struct Reader {
  const std::string& bytes;
  size_t at = 0;
  void take(void* out, size_t n) {
    if (n == 0) return;  // an empty vector's data() may be null, which memcpy must not see
    if (n > bytes.size() - at) throw std::runtime_error("truncated reply from the loader helper");
    std::memcpy(out, bytes.data() + at, n);
    at += n;
  }
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    take(&v, sizeof v);
  }
  void get(std::string& s) {
    uint64_t n = 0;
    get(n);
    if (n > bytes.size() - at) throw std::runtime_error("truncated reply from the loader helper");
    s.assign(bytes.data() + at, n);
    at += n;
  }
  template <class T>
  void get(std::vector<T>& v) {
    uint64_t n = 0;
    get(n);
    if (n > (bytes.size() - at) / sizeof(T)) throw std::runtime_error("truncated reply from the loader helper");
    v.resize(n);
    take(v.data(), n * sizeof(T));
  }
  // A count of elements that each take at least one byte: larger than the bytes left is malformed.
  uint64_t count() {
    uint64_t n = 0;
    get(n);
    if (n > bytes.size() - at) throw std::runtime_error("malformed reply from the loader helper");
    return n;
  }
};

}  // namespace edgebench::wire
