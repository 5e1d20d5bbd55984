// Numbers from untrusted JSON: nlohmann's get<int>() on 1e300 is undefined behaviour (a float
// that does not fit), so every numeric field goes through here. Header-only; needs nlohmann.
#pragma once
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>

#include "edgebench/core/mesh.h"

namespace edgebench {

// The value as T, or MeshError("<what>: ...") when it is not a number representable as T
// (a fraction for an integer type, out of range, NaN).
template <typename T>
T json_number(const nlohmann::json& v, const std::string& what) {
  static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>);
  if (!v.is_number()) throw MeshError(what + ": expected a number, got " + std::string(v.type_name()));
  const long double lo = std::numeric_limits<T>::lowest(), hi = std::numeric_limits<T>::max();
  long double x;
  if (v.is_number_unsigned()) x = static_cast<long double>(v.get<uint64_t>());
  else if (v.is_number_integer()) x = static_cast<long double>(v.get<int64_t>());
  else x = static_cast<long double>(v.get<double>());
  if (!std::isfinite(x) || x < lo || x > hi) throw MeshError(what + ": " + v.dump() + " is out of range");
  if (std::is_integral_v<T> && x != std::floor(x)) throw MeshError(what + ": " + v.dump() + " is not a whole number");
  if (std::is_integral_v<T> && v.is_number_integer()) return v.is_number_unsigned() ? T(v.get<uint64_t>()) : T(v.get<int64_t>());
  return T(x);
}

// j[key] as T (json_number), or `fallback` when j has no such key: never nlohmann's
// j.value(key, fallback), whose conversion is undefined for an out-of-range number (a
// componentType of 5e26 found by fuzz_gltf).
template <typename T>
T json_number_or(const nlohmann::json& j, const char* key, T fallback) {
  return j.is_object() && j.contains(key) ? json_number<T>(j[key], key) : fallback;
}

}  // namespace edgebench
