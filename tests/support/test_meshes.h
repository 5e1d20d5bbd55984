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

// A flat pillow: an n x n grid's top sheet at z = 7 and a bottom sheet at the same positions
// (other interior vertices, reversed faces) joined at the border, x shifted by dx: closed and
// manifold (the two corner cells whose diagonal would join two border vertices, an edge of four
// faces, take the other diagonal), and every top face has the centroid of the bottom face under
// it. The case where meto's order among equal centroids is its std::sort's own.
QuantizedMesh flat_pillow(int n, int step, int dx, int bins = 512);

// Appends `b` to `a` (separate component), offset by `dz` in z.
void append(QuantizedMesh& a, const QuantizedMesh& b, int dz);

std::string to_string(const QuantizedMesh& m);

}  // namespace edgebench::testing
