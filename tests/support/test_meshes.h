// Generated meshes for tests: every shape a tokenizer must survive.
#pragma once
#include <cstdint>
#include <random>
#include <string>

#include "edgebench/core/mesh.h"

namespace edgebench::testing {

// meto's unit cube (SPEC 3's vertices, meto test.py's faces): 8 vertices, 12 faces.
Mesh unit_cube();
// A regular tetrahedron, vertices at +-0.3 (edges 0.6 sqrt 2), faces outward: sharp edges
// and flat faces, the hard case for nearest neighbours far from a surface.
Mesh tetrahedron();
QuantizedMesh cube_quantized();  // the cube through the standard preparation

// n x n quad grid split into 2 n^2 triangles on the integer lattice (coords < bins).
QuantizedMesh grid(int n, int bins = 512);
QuantizedMesh grid(int nx, int ny, int bins);  // 2 nx ny triangles
// Closed UV sphere-like polyhedron on the lattice.
QuantizedMesh lattice_sphere(int rings, int segments);
QuantizedMesh single_triangle();
// Random clean mesh: a grid with random faces removed (holes, several components),
// some faces flipped (inconsistent orientation), and extra faces on existing edges
// (non-manifold edges) or fans sharing a vertex (non-manifold vertices).
QuantizedMesh random_mesh(std::mt19937& rng, int max_grid = 12);

// UV sphere of radius r about the origin with its poles on the Y axis (one pole faces a camera
// on -Y), rings + 1 rows of `segments` vertices; with `normals`, each vertex's outward unit normal.
Mesh uv_sphere(float r, int rings, int segments, bool normals = false);

// Appends `b` to `a` (separate component), offset by `dz` in z.
void append(QuantizedMesh& a, const QuantizedMesh& b, int dz);

std::string to_string(const QuantizedMesh& m);

}  // namespace edgebench::testing
