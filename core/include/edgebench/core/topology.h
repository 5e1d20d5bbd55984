// Topology of a triangle mesh by vertex index: boundary, non-manifold edges and vertices,
// components, orientation consistency, signed volume. What eval scores, prep records and orient
// reports (docs/METRICS.md, docs/PREP.md).
#pragma once
#include <optional>
#include <vector>

#include "edgebench/core/mesh.h"

namespace edgebench {

struct MeshQuality {
  size_t faces = 0, vertices = 0;
  size_t boundary_edges = 0;         // edges with one face
  size_t boundary_loops = 0;         // connected chains of boundary edges (holes and open rims)
  size_t non_manifold_edges = 0;     // edges with three or more faces
  size_t non_manifold_vertices = 0;  // vertices whose faces form more than one fan
  size_t components = 0;             // connected through shared edges
  size_t closed_components = 0;      // components without boundary or non-manifold edges
  size_t outward_closed_components = 0;  // closed components of positive signed volume
  size_t degenerate_faces = 0;       // repeated vertex or zero area
  size_t inconsistent_edges = 0;     // interior manifold edges whose two faces run the same way
  size_t inconsistent_manifold_components = 0;  // edge-manifold components with such an edge
  bool watertight = false;           // no boundary and no non-manifold edge
  // Share of interior manifold edges whose two faces traverse the edge in opposite directions
  // (1.0 for a consistently oriented mesh; empty when there is no such edge).
  std::optional<double> orientation_consistency;
  double signed_volume = 0;          // sum of the faces' signed tetrahedra from the origin (closed: the volume, negative inside-out)
};

// Face f's corners are collinear (exactly: face_cross in double is zero; face_normals.h).
bool is_zero_area_face(const Mesh& mesh, size_t f);

struct ComponentSummary {
  size_t faces = 0;
  bool closed = true;             // every edge has exactly two faces
  size_t inconsistent_edges = 0;  // interior manifold edges whose two faces run the same way
  size_t non_manifold_edges = 0;
  double signed_volume = 0;       // the volume it bounds when closed; negative inside-out
};

struct MeshComponents {
  std::vector<uint32_t> face_component;       // per face: its component, numbered by first face
  std::vector<ComponentSummary> components;
  // Consistently wound patches: faces joined across interior manifold edges whose two faces run
  // the edge in opposite directions, numbered by first face. Reversing a whole patch keeps it
  // consistent, so orientation decides per patch; a patch lies within one component.
  std::vector<uint32_t> face_patch;
  size_t patches = 0;
};

// Vertices are identified by index: weld first (weld_positions) to measure the surface.
// `components`, when given, receives each face's component and patch and each component's
// summary.
// Cost: O(V + F log F).
MeshQuality mesh_quality(const Mesh& mesh, MeshComponents* components = nullptr);

}  // namespace edgebench
