// Face orientation repair (prep's `orient` stage, `tokenize --orient`, Python): make the winding
// consistent within each component and closed components bound their volume outward.
// CGAL (Polygon Mesh Processing) does the hard part; docs/SPEC-NOTES.md says where its rules
// are not a training set's and what edgebench does instead.
#pragma once
#include <optional>
#include <string_view>

#include "edgebench/core/mesh.h"
#include "edgebench/core/topology.h"

namespace edgebench {

enum class OrientMode {
  Keep,        // the file's winding, as it is
  Consistent,  // neighbouring faces agree within each component (the fewer faces flipped)
  Outward,     // consistent, then closed components outward, open ones as their closed siblings
};

inline constexpr std::string_view kOrientModes = "keep, consistent, outward";
std::optional<OrientMode> parse_orient_mode(std::string_view name);
std::string_view orient_mode_name(OrientMode mode);

struct OrientReport {
  size_t flipped_faces = 0;  // faces whose winding orient reversed
  bool used_cgal = false;    // some winding disagreed: CGAL's orient_polygon_soup ran
  bool cut_by_cgal = false;  // CGAL split vertices to orient (non-manifold or non-orientable):
                             // across such a cut an edge may still join opposite windings
  MeshQuality before, after;
};

// Reverses faces in place (vertices and face order never change, so a mesh that needs nothing
// comes back byte-identical). `mesh` should be welded (clean_mesh). Cost: two or three
// mesh_quality passes, O(V + F log F); CGAL's orient_polygon_soup only when some interior edge's
// two faces run the same way.
OrientReport orient_mesh(Mesh& mesh, OrientMode mode);

struct SelfIntersections {
  size_t pairs = 0;     // pairs of faces that meet other than along a shared edge or vertex
  bool capped = false;  // counting stopped at the budget: there are at least `pairs`
};

// CGAL's self_intersections over the mesh (non-manifold vertices split first; two faces that
// share an input vertex only through such a split are not counted, as they only touch there). Cost: O(F log F + k) box intersections, exact predicates.
SelfIntersections count_self_intersections(const Mesh& mesh, size_t budget);

}  // namespace edgebench
