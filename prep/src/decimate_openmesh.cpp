// Quadric decimation through OpenMesh: the only file that includes OpenMesh.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <mutex>

#include "edgebench/prep/augment.h"

namespace edgebench {
namespace {

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;

void silence_openmesh() {
  static std::once_flag once;
  std::call_once(once, [] { omerr().disable(); omlog().disable(); });
}

}  // namespace

bool decimate_mesh(Mesh& mesh, size_t target, std::string& why) {
  silence_openmesh();
  OMesh om;
  std::vector<OMesh::VertexHandle> vh(mesh.vertex_count());
  for (size_t i = 0; i < vh.size(); ++i)
    vh[i] = om.add_vertex(OMesh::Point(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]));
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const auto h = om.add_face(vh[mesh.faces[3 * f]], vh[mesh.faces[3 * f + 1]], vh[mesh.faces[3 * f + 2]]);
    if (!h.is_valid()) {
      why = "decimation skipped: non-manifold mesh";
      return false;
    }
  }
  OpenMesh::Decimater::DecimaterT<OMesh> decimater(om);
  OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
  decimater.add(quadric);
  if (!decimater.initialize()) {
    why = "decimation skipped: decimater did not initialize";
    return false;
  }
  decimater.decimate_to_faces(0, target);
  om.garbage_collection();

  Mesh out;
  out.positions.reserve(3 * om.n_vertices());
  for (const auto& v : om.vertices()) {
    const auto& p = om.point(v);
    out.positions.insert(out.positions.end(), {p[0], p[1], p[2]});
  }
  for (const auto& f : om.faces())
    for (const auto& v : om.fv_range(f)) out.faces.push_back(uint32_t(v.idx()));
  mesh = std::move(out);
  return true;
}

}  // namespace edgebench
