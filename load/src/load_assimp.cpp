// Mesh loading through assimp: flatten the node tree, keep triangles only.
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <filesystem>

#include "edgebench/core/clean.h"
#include "edgebench/load/load.h"
#include "load_checks.h"
#include "edgebench/core/text_file.h"

namespace edgebench {
namespace {
namespace fs = std::filesystem;

// File access for one import, confined to the input file's folder: a glTF buffer or an OBJ
// material library that points elsewhere (../, absolute paths, a symlink leading out) is
// refused, never read. Cost: a lexical check and one lstat per path component below the
// folder, cached per path; a full realpath only when a component is a symlink or the path
// has a ".." (which the kernel resolves after symlinks, not lexically). A realpath of every
// requested path cost ~70 system calls per input, 0.3 ms in a VM.
class ConfinedIOSystem : public Assimp::DefaultIOSystem {
 public:
  explicit ConfinedIOSystem(const std::string& input)
      : absolute_input_(fs::absolute(input)), input_(absolute_input_.lexically_normal()), root_(input_.parent_path()) {}

  bool Exists(const char* file) const override { return allowed(file) && DefaultIOSystem::Exists(file); }

  Assimp::IOStream* Open(const char* file, const char* mode) override {
    return allowed(file) ? DefaultIOSystem::Open(file, mode) : nullptr;
  }

  const std::vector<std::string>& refused() const { return refused_; }

 private:
  bool allowed(const char* file) const {
    auto [it, inserted] = verdicts_.try_emplace(file, false);
    if (inserted) it->second = inside_root(fs::absolute(file));
    if (!it->second) refused_.push_back(file);
    return it->second;
  }

  bool inside_root(const fs::path& raw) const {
    const fs::path p = raw.lexically_normal();
    if (p == input_) return true;  // the input itself, even when it is a symlink
    if (std::find(raw.begin(), raw.end(), fs::path("..")) != raw.end()) return resolves_inside_root(raw);
    auto [r, q] = std::mismatch(root_.begin(), root_.end(), p.begin(), p.end());
    if (r != root_.end() || q == p.end()) return false;
    std::error_code ec;
    fs::path walked = root_;
    for (; q != p.end(); ++q) {
      walked /= *q;
      if (fs::is_symlink(fs::symlink_status(walked, ec))) return resolves_inside_root(p);
    }
    return true;
  }

  // The physical check: the real path against the input's real folder.
  bool resolves_inside_root(const fs::path& p) const {
    std::error_code ec, root_ec;
    const fs::path real = fs::weakly_canonical(p, ec);
    const fs::path real_root = fs::weakly_canonical(absolute_input_, root_ec).parent_path();
    auto [r, q] = std::mismatch(real_root.begin(), real_root.end(), real.begin(), real.end());
    return !ec && !root_ec && r == real_root.end();
  }

  fs::path absolute_input_, input_, root_;
  mutable std::map<std::string, bool> verdicts_;
  mutable std::vector<std::string> refused_;
};

struct Flattener {
  const aiScene* scene;
  const LoadOptions& options;
  Mesh& out;

  void append_mesh(const aiMesh* m, const aiMatrix4x4& transform) {
    if (!m->HasPositions()) return;
    const auto base = static_cast<uint32_t>(out.vertex_count());
    aiMatrix3x3 normal_transform(transform);
    // A mirroring transform (negative determinant) turns counter-clockwise triangles clockwise;
    // glTF says to flip them back, and mirrored instances in other formats mean the same.
    const bool mirrored = normal_transform.Determinant() < 0;
    normal_transform.Inverse().Transpose();
    for (unsigned i = 0; i < m->mNumVertices; ++i) {
      aiVector3D p = transform * m->mVertices[i];
      out.positions.insert(out.positions.end(), {p.x, p.y, p.z});
    }
    if (options.keep_attributes) append_attributes(m, normal_transform);
    for (unsigned i = 0; i < m->mNumFaces; ++i) {
      const aiFace& f = m->mFaces[i];
      if (f.mNumIndices != 3) continue;  // points and lines; polygons were triangulated
      for (int k : {0, mirrored ? 2 : 1, mirrored ? 1 : 2}) {
        if (f.mIndices[k] >= m->mNumVertices) throw MeshError("face index out of range in mesh '" + std::string(m->mName.C_Str()) + "'");
        out.faces.push_back(base + f.mIndices[k]);
      }
      if (options.keep_attributes) out.face_material.push_back(m->mMaterialIndex);
    }
  }

  // Attribute arrays stay aligned with positions: a mesh without an attribute gets defaults
  // (zero normal, zero UV, white), so one scene's meshes share one layout.
  void append_attributes(const aiMesh* m, const aiMatrix3x3& normal_transform) {
    for (unsigned i = 0; i < m->mNumVertices; ++i) {
      aiVector3D n = m->HasNormals() ? (normal_transform * m->mNormals[i]).NormalizeSafe()
                                     : aiVector3D(0, 0, 0);
      out.normals.insert(out.normals.end(), {n.x, n.y, n.z});
      aiVector3D uv = m->HasTextureCoords(0) ? m->mTextureCoords[0][i] : aiVector3D(0, 0, 0);
      out.uvs.insert(out.uvs.end(), {uv.x, uv.y});
      aiColor4D c = m->HasVertexColors(0) ? m->mColors[0][i] : aiColor4D(1, 1, 1, 1);
      out.colors.insert(out.colors.end(), {c.r, c.g, c.b, c.a});
    }
  }

  void visit(const aiNode* node, const aiMatrix4x4& parent) {
    if (!node) return;  // some importers leave empty child slots (an OpenGEX test file of the second corpus)
    const aiMatrix4x4 transform = parent * node->mTransformation;
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      unsigned index = node->mMeshes[i];
      if (index < scene->mNumMeshes) append_mesh(scene->mMeshes[index], transform);
    }
    for (unsigned i = 0; i < node->mNumChildren; ++i) visit(node->mChildren[i], transform);
  }
};

void check_scene(const aiScene* scene) {
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* m = scene->mMeshes[i];
    if (!m || (m->mNumVertices > 0 && !m->mVertices) || (m->mNumFaces > 0 && !m->mFaces))
      throw MeshError("mesh " + std::to_string(i) + " has no vertex or face data");
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices == 0 || !face.mIndices)
        throw MeshError("mesh " + std::to_string(i) + " face " + std::to_string(f) + " has no indices");
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= m->mNumVertices)
          throw MeshError("mesh " + std::to_string(i) + " face " + std::to_string(f) + " indexes vertex " +
                          std::to_string(face.mIndices[k]) + " of " + std::to_string(m->mNumVertices));
    }
  }
}

// Formats with element counts in a header (PLY, OFF): a count the file cannot hold is refused
// before assimp allocates for it (a 2^31-vertex header on a 300-byte file).
void check_declared_counts(const std::string& path, const std::string& ext) {
  if (ext != ".ply" && ext != ".off") return;
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const uint64_t size = fs::file_size(path, ec);
  std::string line;
  auto refuse = [&](uint64_t count) {
    if (count > size)
      throw MeshError("header declares " + std::to_string(count) + " elements but the file has only " +
                      std::to_string(size) + " bytes (truncated or hostile)");
  };
  if (ext == ".off") {
    std::getline(in, line);
    unsigned long long v = 0, f = 0;
    if (line.find("OFF") != std::string::npos && std::getline(in, line) && std::sscanf(line.c_str(), "%llu %llu", &v, &f) == 2)
      refuse(v + f);
    return;
  }
  for (int lines = 0; std::getline(in, line) && lines < 10000; ++lines) {
    if (line.rfind("end_header", 0) == 0) break;
    unsigned long long count = 0;
    char name[64];
    if (std::sscanf(line.c_str(), "element %63s %llu", name, &count) == 2) refuse(count);
  }
}

// A texture is kept when it is embedded or a file inside the input's folder; otherwise the
// material keeps only its name and the renderer falls back to the base colour (and says so).
// The material assimp makes up for a file that has none: "DefaultMaterial" (OBJ without MTL,
// STL, glTF without materials) or PLY's unnamed one. Its colour differs by importer (0.6 for
// OBJ, 1.0 for STL and PLY); such a file gets the documented grey of Material instead.
bool is_stand_in_material(const aiMaterial* m, const std::string& ext) {
  aiString name;
  m->Get(AI_MATKEY_NAME, name);
  const bool textured = m->GetTextureCount(aiTextureType_DIFFUSE) + m->GetTextureCount(aiTextureType_BASE_COLOR) > 0;
  return !textured && (std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME || (ext == ".ply" && name.length == 0));
}

Material convert_material(const aiScene* scene, const aiMaterial* m, ConfinedIOSystem& io, const fs::path& folder,
                          const std::string& ext) {
  Material out;
  if (is_stand_in_material(m, ext)) return out;  // no texture either: the grey alone
  aiColor4D c;
  const bool pbr = m->Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS;
  if (pbr || m->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) {
    out.base_color[0] = c.r, out.base_color[1] = c.g, out.base_color[2] = c.b, out.base_color[3] = c.a;
  }
  if (pbr) {  // glTF: its factors, defaults 1 and 1 where the file leaves them out
    ai_real metallic = 1, roughness = 1;
    m->Get(AI_MATKEY_METALLIC_FACTOR, metallic);
    m->Get(AI_MATKEY_ROUGHNESS_FACTOR, roughness);
    out.metallic = std::clamp(float(metallic), 0.0f, 1.0f), out.roughness = std::clamp(float(roughness), 0.0f, 1.0f);
  }
  aiString tex;
  if (m->GetTexture(aiTextureType_BASE_COLOR, 0, &tex) != AI_SUCCESS &&
      m->GetTexture(aiTextureType_DIFFUSE, 0, &tex) != AI_SUCCESS)
    return out;
  out.base_color_texture = tex.C_Str();
  // glTF's baseColorFactor multiplies its texture; a diffuse map in older formats (OBJ's
  // map_Kd) replaces the diffuse colour, as Blender's importers read it (exporters often
  // write Kd 0 next to a map).
  if (!pbr) out.base_color[0] = out.base_color[1] = out.base_color[2] = 1.0f;
  if (scene->GetEmbeddedTexture(tex.C_Str())) return out;  // resolved to an image by the caller
  const std::string file = (folder / fs::path(out.base_color_texture)).lexically_normal().string();
  if (io.Exists(file.c_str())) out.texture_file = file;
  return out;
}

// Compressed embedded textures (PNG/JPEG in a GLB) are kept as bytes; raw ARGB ones
// (mHeight != 0, rare) are not, and their materials fall back to the base colour.
void keep_embedded_textures(const aiScene* scene, Mesh& mesh) {
  std::map<const aiTexture*, int> kept;
  for (Material& material : mesh.materials) {
    const aiTexture* t = material.base_color_texture.empty() ? nullptr : scene->GetEmbeddedTexture(material.base_color_texture.c_str());
    if (!t || t->mHeight != 0 || !t->pcData) continue;
    if (auto it = kept.find(t); it != kept.end()) {
      material.texture_image = it->second;
      continue;
    }
    kept[t] = int(mesh.images.size());
    EncodedImage image;
    image.format = t->achFormatHint;
    const auto* bytes = reinterpret_cast<const uint8_t*>(t->pcData);
    image.bytes.assign(bytes, bytes + t->mWidth);
    material.texture_image = int(mesh.images.size());
    mesh.images.push_back(std::move(image));
  }
}

}  // namespace

std::string reason_without_path(const std::string& message, const std::string& path) {
  return message.rfind(path + ": ", 0) == 0 ? message.substr(path.size() + 2) : message;
}

bool is_supported_mesh_file(const std::string& path) {
  // assimp's extension list, read once: building an Importer costs about a millisecond.
  static const std::set<std::string> extensions = [] {
    std::set<std::string> out;
    aiString list;
    Assimp::Importer().GetExtensionList(list);
    std::string all = list.C_Str();  // "*.3ds;*.obj;..."
    for (size_t start = 0; start < all.size();) {
      size_t end = all.find(';', start);
      if (end == std::string::npos) end = all.size();
      std::string ext = all.substr(start, end - start);
      if (ext.rfind("*.", 0) == 0) out.insert(ext.substr(1));
      start = end + 1;
    }
    return out;
  }();
  return extensions.count(lower_extension(path)) > 0;
}

bool is_mesh_file_for_scan(const std::string& path) {
  return lower_extension(path) != ".xml" && is_supported_mesh_file(path);
}

Mesh load_mesh(const std::string& path, const LoadOptions& options) try {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw MeshError(path + ": no such file");
  if (!is_supported_mesh_file(path)) throw MeshError(path + ": unsupported format");
  check_declared_counts(path, lower_extension(path));
  std::vector<std::string> notes;
  std::optional<PlainGltf> plain;
  if (const std::optional<GltfFile> gltf = check_gltf_structure(path, lower_extension(path))) {
    if (options.max_declared_faces > 0) {
      const uint64_t declared = declared_triangles(gltf->json);
      if (declared > options.max_declared_faces)
        throw MeshError("too many faces in the file (" + std::to_string(declared) + " declared > " +
                        std::to_string(options.max_declared_faces) + ")");
    }
    notes = gltf_notes(gltf->json);
    plain = plain_gltf(path, *gltf);
    if (plain) notes.insert(notes.end(), plain->notes.begin(), plain->notes.end());
  }  // the JSON is freed before assimp parses the file again

  Assimp::Importer importer;
  auto* io = new ConfinedIOSystem(path);  // owned by the importer
  importer.SetIOHandler(io);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Import without post-processing, check the geometry ourselves, then triangulate: assimp's
  // post-processing trusts indices and crashes on hostile files. (aiProcess_ValidateDataStructure
  // would also reject whole files for animation-key quirks the suite never reads.)
  // An absolute path: assimp joins referenced files (OBJ material libraries) onto the input's
  // folder, and gets that wrong for relative paths that start with "../".
  const aiScene* scene = plain ? importer.ReadFileFromMemory(plain->glb.data(), plain->glb.size(), 0, "glb")
                               : importer.ReadFile(fs::absolute(path).string(), 0);
  if (scene) {
    check_scene(scene);
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_SortByPType);
  }
  if (!scene || !scene->mRootNode) {
    // A refused reference that the importer needed (a glTF buffer): say so. An optional one
    // (an OBJ material library) only costs the materials.
    if (!io->refused().empty())
      throw MeshError(path + ": refers to a file outside its folder: " + io->refused().front());
    std::string reason = importer.GetErrorString();
    // assimp turns an allocation failure into this text: say what it usually means.
    if (reason == "std::bad_alloc") reason = "the importer ran out of memory (a count in the file larger than its data?)";
    throw MeshError(path + ": cannot read: " + (reason.empty() ? "unknown assimp error" : reason));
  }
  Mesh mesh;
  Flattener{scene, options, mesh}.visit(scene->mRootNode, aiMatrix4x4());
  if (mesh.face_count() == 0) throw MeshError(path + ": no triangles in the file");
  validate_mesh(mesh);
  mesh.notes = std::move(notes);
  if (options.keep_attributes) {
    const fs::path folder = fs::absolute(path).parent_path();
    for (unsigned i = 0; i < scene->mNumMaterials; ++i)
      mesh.materials.push_back(convert_material(scene, scene->mMaterials[i], *io, folder, lower_extension(path)));
    keep_embedded_textures(scene, mesh);
  }
  return mesh;
} catch (const MeshError& e) {
  const std::string what = e.what();
  if (what.rfind(path, 0) == 0) throw;
  throw MeshError(path + ": " + what);
}

}  // namespace edgebench
