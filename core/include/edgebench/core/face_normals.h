// Face normals: the one cross product every library uses (topology, sampling, metrics, the
// tokenizer's shape signature, render), with the degenerate-face rule as a parameter (as libigl's
// per_face_normals).
#pragma once
#include <cstdint>
#include <vector>

#include "edgebench/core/mesh.h"

namespace edgebench {

// out = a x b.
template <class T>
void cross(const T a[3], const T b[3], T out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

// (p1 - p0) x (p2 - p0) for the face whose corner indices are corners[0..2] into the xyz array
// `coords` (float positions, uint16 quantized coordinates, double camera-space points), computed
// in T: not normalized, its length twice the face's area, zero for collinear corners.
template <class T, class Coord>
void face_cross(const Coord* coords, const uint32_t* corners, T out[3]) {
  const Coord* p[3] = {&coords[3 * size_t(corners[0])], &coords[3 * size_t(corners[1])], &coords[3 * size_t(corners[2])]};
  const T u[3] = {T(p[1][0]) - T(p[0][0]), T(p[1][1]) - T(p[0][1]), T(p[1][2]) - T(p[0][2])};
  const T v[3] = {T(p[2][0]) - T(p[0][0]), T(p[2][1]) - T(p[0][1]), T(p[2][2]) - T(p[0][2])};
  cross(u, v, out);
}

// normals = the unit normal of every face by its winding (3 per face), computed in T (float or
// double) from the float positions; a face of zero area gets `degenerate` (libigl's Z: zeros,
// NaNs or a fixed direction). twice_areas, when given, gets each face's |face_cross| (twice its
// area). Cost: O(F), one square root and one division per face.
template <class T>
void face_normals(const Mesh& mesh, const T degenerate[3], std::vector<T>& normals, std::vector<T>* twice_areas = nullptr);

}  // namespace edgebench
