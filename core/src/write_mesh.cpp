// OBJ and binary PLY writers.
#include <cstdio>
#include <memory>
#include <string>

#include "edgebench/core/write.h"

namespace edgebench {
namespace {

using File = std::unique_ptr<FILE, int (*)(FILE*)>;

File open_for_writing(const std::string& path) {
  File f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) throw MeshError(path + ": cannot open for writing");
  return f;
}

void finish(File& f, const std::string& path) {
  bool ok = std::ferror(f.get()) == 0;
  ok = std::fclose(f.release()) == 0 && ok;
  if (!ok) throw MeshError(path + ": write failed (disk full?)");
}

bool has_normals(const Mesh& mesh) { return mesh.normals.size() == mesh.positions.size() && !mesh.normals.empty(); }

}  // namespace

void write_obj(const std::string& path, const Mesh& mesh) {
  File f = open_for_writing(path);
  std::fprintf(f.get(), "# edgebench: %zu vertices, %zu faces\n", mesh.vertex_count(), mesh.face_count());
  const float* p = mesh.positions.data();
  for (size_t i = 0; i < mesh.vertex_count(); ++i)
    std::fprintf(f.get(), "v %.9g %.9g %.9g\n", p[3 * i], p[3 * i + 1], p[3 * i + 2]);
  const bool normals = has_normals(mesh);
  for (size_t i = 0; normals && i < mesh.vertex_count(); ++i) {
    const float* n = &mesh.normals[3 * i];
    std::fprintf(f.get(), "vn %.7g %.7g %.7g\n", n[0], n[1], n[2]);
  }
  for (size_t i = 0; i < mesh.face_count(); ++i) {
    const uint32_t* t = &mesh.faces[3 * i];
    if (normals)
      std::fprintf(f.get(), "f %u//%u %u//%u %u//%u\n", t[0] + 1, t[0] + 1, t[1] + 1, t[1] + 1, t[2] + 1, t[2] + 1);
    else
      std::fprintf(f.get(), "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
  }
  finish(f, path);
}

void write_ply(const std::string& path, const Mesh& mesh) {
  File f = open_for_writing(path);
  const bool normals = has_normals(mesh);
  std::fprintf(f.get(), "ply\nformat binary_little_endian 1.0\ncomment edgebench\nelement vertex %zu\n"
               "property float x\nproperty float y\nproperty float z\n", mesh.vertex_count());
  if (normals) std::fprintf(f.get(), "property float nx\nproperty float ny\nproperty float nz\n");
  std::fprintf(f.get(), "element face %zu\nproperty list uchar int vertex_indices\nend_header\n", mesh.face_count());
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    std::fwrite(&mesh.positions[3 * i], sizeof(float), 3, f.get());
    if (normals) std::fwrite(&mesh.normals[3 * i], sizeof(float), 3, f.get());
  }
  for (size_t i = 0; i < mesh.face_count(); ++i) {
    const unsigned char n = 3;
    const int32_t t[3] = {int32_t(mesh.faces[3 * i]), int32_t(mesh.faces[3 * i + 1]), int32_t(mesh.faces[3 * i + 2])};
    std::fwrite(&n, 1, 1, f.get());
    std::fwrite(t, sizeof(int32_t), 3, f.get());
  }
  finish(f, path);
}

void write_mesh(const std::string& path, const Mesh& mesh) {
  auto ends_with = [&](const char* ext) {
    std::string e(ext);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends_with(".obj")) return write_obj(path, mesh);
  if (ends_with(".ply")) return write_ply(path, mesh);
  throw MeshError(path + ": unknown output format (use .obj or .ply)");
}

}  // namespace edgebench
