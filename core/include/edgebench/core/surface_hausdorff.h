// The symmetric Hausdorff distance between two triangle surfaces (every point of each, not
// samples), bounded from both sides: what prep's near-duplicate dedupe measures before it drops
// a mesh (docs/SPEC-NOTES.md, "Near duplicates").
#pragma once
#include <cstddef>
#include <limits>

#include "edgebench/core/mesh.h"

namespace edgebench {

struct HausdorffOptions {
  double tolerance = 0.05;  // refine until upper - lower <= this (or the budget ends)
  double good_enough = 0;   // ... or until upper <= this (a decision "within X" needs no more)
  // Stop as soon as lower exceeds this (the answer "farther than stop_above" is then certain).
  double stop_above = std::numeric_limits<double>::infinity();
  size_t max_pieces = size_t(1) << 20;  // triangle pieces refined per direction, at most
};

// The true distance lies in [lower, upper]: lower is the distance of some point of one surface
// (a corner of a refined piece) to the other, upper holds for every point. A piece T of a
// face is bounded by min over the other surface's faces t of max over T's corners of d(corner,
// t) (d(., t) is convex, so its maximum over T is at a corner) and by the largest corner
// distance plus the piece's covering radius (d(., B) is 1-Lipschitz; every point of a triangle
// lies within longest edge / sqrt(3) of a corner); pieces whose bound exceeds both lower +
// tolerance and good_enough are split in four. Nearest faces come from Embree point queries (exact
// point-triangle distances in double on candidates). Empty against non-empty: both +inf.
// Cost: O((V + pieces) log F) queries; near-identical meshes need few pieces (each face's twin
// bounds it), a retriangulated one about (seam length / tolerance) more per seam.
struct HausdorffBounds {
  double lower = 0, upper = 0;
};
HausdorffBounds surface_hausdorff(const Mesh& a, const Mesh& b, const HausdorffOptions& options = {});

}  // namespace edgebench
