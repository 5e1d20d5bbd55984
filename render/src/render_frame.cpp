#include "edgebench/core/quantize.h"
#include "edgebench/render/render.h"

namespace edgebench::render {

Mesh to_render_frame(Mesh mesh) {
  normalize_mesh(mesh, 0.5);  // bound 0.5: longest side 1, inside [-0.5, 0.5]^3
  // glTF (x, y, z) -> Blender (x, -z, y), as Blender's glTF importer does.
  auto turn = [](std::vector<float>& v) {
    for (size_t i = 0; i + 2 < v.size(); i += 3) {
      const float y = v[i + 1], z = v[i + 2];
      v[i + 1] = -z, v[i + 2] = y;
    }
  };
  turn(mesh.positions);
  turn(mesh.normals);
  return mesh;
}

}  // namespace edgebench::render
