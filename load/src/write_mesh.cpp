// OBJ and binary PLY writers.
#include <bit>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "edgebench/load/write.h"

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

static_assert(std::endian::native == std::endian::little, "binary PLY writer assumes a little-endian host");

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

namespace {

template <typename T>
void append_raw(std::string& out, const T* values, size_t count) {
  out.append(reinterpret_cast<const char*>(values), count * sizeof(T));
}

// One layout for both mesh types: vertex properties, then `uchar count, int indices` faces.
std::string ply_header(size_t vertices, size_t faces, const char* type, bool normals) {
  std::string h = "ply\nformat binary_little_endian 1.0\ncomment edgebench\nelement vertex " + std::to_string(vertices) + "\n";
  for (const char* axis : {"x", "y", "z"}) h += std::string("property ") + type + " " + axis + "\n";
  if (normals) h += "property float nx\nproperty float ny\nproperty float nz\n";
  return h + "element face " + std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

void append_faces(std::string& out, const std::vector<uint32_t>& faces) {
  for (size_t i = 0; i + 2 < faces.size(); i += 3) {
    const unsigned char n = 3;
    const int32_t t[3] = {int32_t(faces[i]), int32_t(faces[i + 1]), int32_t(faces[i + 2])};
    append_raw(out, &n, 1);
    append_raw(out, t, 3);
  }
}

}  // namespace

std::string ply_bytes(const Mesh& mesh) {
  const bool normals = has_normals(mesh);
  std::string out = ply_header(mesh.vertex_count(), mesh.face_count(), "float", normals);
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    append_raw(out, &mesh.positions[3 * i], 3);
    if (normals) append_raw(out, &mesh.normals[3 * i], 3);
  }
  append_faces(out, mesh.faces);
  return out;
}

std::string ply_bytes(const QuantizedMesh& mesh) {
  std::string out = ply_header(mesh.vertex_count(), mesh.face_count(), "ushort", false);
  append_raw(out, mesh.coords.data(), mesh.coords.size());
  append_faces(out, mesh.faces);
  return out;
}

QuantizedMesh parse_quantized_ply(const std::string& bytes, int bins) {
  const size_t end = bytes.find("end_header\n");
  if (bytes.rfind("ply\n", 0) != 0 || end == std::string::npos) throw MeshError("not a PLY file");
  size_t vertices = 0, faces = 0;
  if (std::sscanf(bytes.c_str() + bytes.find("element vertex"), "element vertex %zu", &vertices) != 1 ||
      bytes.find("element face") == std::string::npos ||
      std::sscanf(bytes.c_str() + bytes.find("element face"), "element face %zu", &faces) != 1)
    throw MeshError("PLY header without vertex and face counts");
  if (ply_header(vertices, faces, "ushort", false) != bytes.substr(0, end + 11))
    throw MeshError("not an edgebench quantized PLY (unexpected properties)");
  const size_t body = end + 11;
  if (bytes.size() != body + vertices * 6 + faces * 13) throw MeshError("PLY body size does not match its header");
  QuantizedMesh m;
  m.bins = bins;
  m.coords.resize(3 * vertices);
  std::memcpy(m.coords.data(), bytes.data() + body, vertices * 6);
  m.faces.resize(3 * faces);
  for (size_t f = 0; f < faces; ++f) {
    const char* p = bytes.data() + body + vertices * 6 + f * 13;
    if (p[0] != 3) throw MeshError("PLY face is not a triangle");
    int32_t t[3];
    std::memcpy(t, p + 1, sizeof t);
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || size_t(t[k]) >= vertices) throw MeshError("PLY face index out of range");
      m.faces[3 * f + k] = uint32_t(t[k]);
    }
  }
  return m;
}

void write_ply(const std::string& path, const Mesh& mesh) {
  const std::string bytes = ply_bytes(mesh);
  File f = open_for_writing(path);
  std::fwrite(bytes.data(), 1, bytes.size(), f.get());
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
