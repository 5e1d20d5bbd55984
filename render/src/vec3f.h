// The float 3-vector of render's shading and studio lattice, with the few operations they use.
#pragma once
#include <cmath>

namespace edgebench::render {

struct Vec3f {
  float x, y, z;
};
inline Vec3f operator+(Vec3f a, Vec3f b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3f operator-(Vec3f a, Vec3f b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3f operator*(float s, Vec3f a) { return {s * a.x, s * a.y, s * a.z}; }
inline float dot(Vec3f a, Vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float length(Vec3f a) { return std::sqrt(dot(a, a)); }
// a / |a|, or zero for a zero vector.
inline Vec3f unit(Vec3f a) {
  const float l = length(a);
  return l > 0 ? (1 / l) * a : Vec3f{0, 0, 0};
}

}  // namespace edgebench::render
