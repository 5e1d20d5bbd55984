// Face orientation repair (prep's `orient` stage, `tokenize --orient`, Python): make the winding
// consistent within each component and closed components bound their volume outward.
// CGAL (Polygon Mesh Processing) does the hard part; docs/SPEC-NOTES.md says where its rules
// are not a training set's and what edgebench does instead.
#pragma once
#include <optional>
#include <string_view>

#include "edgebench/core/mesh.h"
#include "edgebench/core/outside_visibility.h"
#include "edgebench/core/topology.h"

namespace edgebench {

enum class OrientMode {
  Keep,        // the file's winding, as it is
  Consistent,  // neighbouring faces agree within each component (the fewer faces flipped)
  Outward,     // consistent, then closed components outward, open patches to the side the outside sees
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
  // The front-facing share of the outside-visible area (outside_visibility.h) with the file's
  // winding and after orient; nullopt when no ray hit the mesh.
  std::optional<double> front_share_before, front_share_after;
  size_t patches = 0;               // consistently wound patches (MeshComponents::face_patch) after orient
  size_t patches_flipped_by_view = 0;  // patches reversed because the outside saw mostly their back
                                       // (closed ones of negative volume not counted)
  size_t patches_undecided = 0;     // open patches seen about as much from the front as from the back
                                    // (within 2% of their rays) or not at all: a horizontal one
                                    // faces up, others follow the closed parts (a mirrored file)
  size_t components_restored = 0;   // components put back as the file wound them: the outside saw
                                    // less of their fronts after orienting (orient_mesh)
};

// Reverses faces in place (vertices and face order never change, so a mesh that needs nothing
// comes back byte-identical). `mesh` should be welded (clean_mesh). Outward: each consistently
// wound patch by what the outside sees of it (more rays hit its back than its front: reversed);
// a patch seen about equally from both sides or not at all turns outward by its closed
// component's volume, faces up (+Y) when it is open and mostly horizontal, and otherwise
// reverses only when most closed faces were inside-out (a mirrored file). A component the
// outside would then see less of from the front than with the file's winding keeps the file's
// winding. Every mode measures the front-facing shares (also under keep, so prep reports them).
// Cost: two or three mesh_quality passes, O(V + F log F), one outside_visibility (about 2 ms for
// a few thousand faces); CGAL's orient_polygon_soup only when some interior edge's two faces run
// the same way.
OrientReport orient_mesh(Mesh& mesh, OrientMode mode, const VisibilityOptions& visibility = {});

// After quantization merged vertices (a part prep oriented open can close up when its rim's
// vertices share bins): reverses each closed, consistently wound component of negative volume
// that the outside does not see more of from the front (as orient_mesh decides closed parts),
// so what is written holds no inside-out closed part. Returns the faces reversed (0: `mesh`
// untouched). Cost: one mesh_quality pass; one outside_visibility when some closed component
// has negative volume.
size_t turn_closed_components_outward(QuantizedMesh& mesh, const VisibilityOptions& visibility = {});

struct SelfIntersections {
  size_t pairs = 0;     // pairs of faces that meet other than along a shared edge or vertex
  bool capped = false;  // counting stopped at the budget: there are at least `pairs`
};

// CGAL's self_intersections over the mesh (non-manifold vertices split first; two faces that
// share an input vertex only through such a split are not counted, as they only touch there). Cost: O(F log F + k) box intersections, exact predicates.
SelfIntersections count_self_intersections(const Mesh& mesh, size_t budget);

}  // namespace edgebench
