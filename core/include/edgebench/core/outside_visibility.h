// Which side of each face the outside sees: the measure behind `orient = "outward"` for open
// parts (a sheet has no inside, but a viewer outside the object sees its front or its back),
// the front-facing share prep, stats and eval report, and what a render preview's back-face
// tint shows (docs/SPEC-NOTES.md, "Orientation repair").
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "edgebench/core/mesh.h"

namespace edgebench {

struct VisibilityOptions {
  int directions = 48;  // view directions over the sphere, in opposite pairs (rounded up to even)
  int resolution = 24;  // rays per side of each direction's square grid across the bounding sphere
};

// Per face, how many rays first hit it on its front (the side its counter-clockwise winding
// faces) and on its back. The counts belong to the positions, not the winding: a reversed face
// swaps them.
struct FaceVisibility {
  std::vector<uint32_t> front, back;
  uint64_t rays = 0;  // rays cast
};

// Orthographic rays from `directions` fixed directions (a Fibonacci sphere and each point's
// opposite), `resolution`^2 per direction on a square grid across the bounding sphere (box
// centre, half the box diagonal); each ray's first hit (Embree, robust mode) counts for that
// face's front or back. Every ray represents the same area, so the counts are the outside-visible
// area. Zero-area faces count for neither side. Deterministic: the same mesh gives the same
// counts. Cost: an Embree BVH build, O(F log F), then directions x resolution^2 rays
// (48 x 24^2 = 27,648 by default, about 2 ms for a few thousand faces).
FaceVisibility outside_visibility(const Mesh& mesh, const VisibilityOptions& options = {});

// A mesh "mostly back-facing from outside" has a front-facing share below this: a sheet seen
// alike from both sides sits at 0.5 give or take the rays' sampling (a few rays in ten
// thousand), which says nothing about its winding.
inline constexpr double kMostlyBackFacingBelow = 0.49;

// front / (front + back) over all faces, the faces with reversed[f] != 0 counted the other way
// round (`reversed` empty: none); nullopt when no ray hit the mesh.
std::optional<double> front_facing_share(const FaceVisibility& visibility, const std::vector<uint8_t>& reversed = {});

}  // namespace edgebench
