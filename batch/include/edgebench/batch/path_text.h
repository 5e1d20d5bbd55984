// File names are bytes, JSON strings are UTF-8. A name that is not valid UTF-8 (an old Latin-1
// archive, a broken unzip) must still be named exactly in every log and record, so that the
// failure log always points at a file that exists. The rule (docs/PREP.md, "File names"):
//   - valid UTF-8: the field holds the name as is;
//   - otherwise: the field holds a readable form (each invalid byte as the text `\xHH`) and a
//     sibling field `<field>_hex` holds every byte of the name in lowercase hex.
// Readers take `<field>_hex` when present (path_field). Header-only; needs nlohmann.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "edgebench/core/mesh.h"

namespace edgebench {

// Length of the valid UTF-8 sequence starting at s[i] (1..4), or 0 when s[i] starts none.
// Strict: no overlong forms, no surrogates, nothing above U+10FFFF.
inline size_t utf8_sequence_length(std::string_view s, size_t i) {
  const auto b = [&](size_t k) { return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : 0u; };
  const unsigned c = b(0);
  const auto cont = [&](size_t k) { return (b(k) & 0xC0u) == 0x80u; };
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    const unsigned lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    return b(1) >= lo && b(1) <= hi && cont(2) ? 3 : 0;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    const unsigned lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    return b(1) >= lo && b(1) <= hi && cont(2) && cont(3) ? 4 : 0;
  }
  return 0;
}

inline bool is_valid_utf8(std::string_view s) {
  for (size_t i = 0; i < s.size();) {
    const size_t n = utf8_sequence_length(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

// The name for people: valid UTF-8 kept, every other byte as `\xHH`. For messages on stderr
// and the readable half of a JSON field; it is lossless only together with the hex field.
inline std::string printable_name(std::string_view s) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size();) {
    const size_t n = utf8_sequence_length(s, i);
    if (n == 0) {
      const auto c = static_cast<unsigned char>(s[i++]);
      out += "\\x", out += digits[c >> 4], out += digits[c & 15];
    } else {
      out.append(s.substr(i, n)), i += n;
    }
  }
  return out;
}

inline std::string hex_bytes(std::string_view s) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : s) out += digits[c >> 4], out += digits[c & 15];
  return out;
}

// 16 lowercase hex digits: how content hashes and XXH3 checksums are written.
inline std::string hex64(uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) out[size_t(i)] = digits[v & 15];
  return out;
}

// Sets j[key] (and j[key + "_hex"] when `name` is not valid UTF-8) by the rule above.
inline void put_name_field(nlohmann::json& j, const std::string& key, const std::string& name) {
  if (is_valid_utf8(name)) {
    j[key] = name;
    return;
  }
  j[key] = printable_name(name);
  j[key + "_hex"] = hex_bytes(name);
}

// The exact bytes of a field written by put_name_field. Throws MeshError on a malformed hex field.
inline std::string name_field(const nlohmann::json& j, const std::string& key) {
  const auto hex = j.find(key + "_hex");
  if (hex == j.end()) return j.at(key).get<std::string>();
  const std::string h = hex->get<std::string>();
  auto nibble = [&](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    throw MeshError(key + "_hex: not lowercase hex");
  };
  if (h.size() % 2) throw MeshError(key + "_hex: odd length");
  std::string out;
  for (size_t i = 0; i < h.size(); i += 2) out += char(nibble(h[i]) * 16 + nibble(h[i + 1]));
  return out;
}

}  // namespace edgebench
