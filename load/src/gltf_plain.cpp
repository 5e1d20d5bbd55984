// glTF 2.0 as it is shipped for the web, turned into the plain glTF assimp reads correctly
// (issue 15): meshopt-compressed views decoded, quantized attributes (KHR_mesh_quantization)
// and sparse accessors made float, KHR_texture_transform baked into the UVs of the base colour
// texture, spec-gloss diffuse made the base colour, GPU instances made nodes, skinned meshes
// posed by their joints' rest transforms. A file that needs none of it is left to assimp as is,
// so plain GLB costs one scan of its JSON. Cost otherwise: one copy of each converted
// accessor plus one GLB in memory.
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <set>

#include "edgebench/core/json_number.h"
#include "edgebench/core/mesh.h"
#include "gltf_document.h"
#include "load_checks.h"

namespace edgebench {
namespace {

using nlohmann::json;

// Extensions this file converts away; after it, assimp never sees them.
const std::set<std::string> kConverted = {"KHR_mesh_quantization", "EXT_meshopt_compression", "KHR_meshopt_compression",
                                          "EXT_mesh_gpu_instancing", "KHR_texture_transform",
                                          "KHR_materials_pbrSpecularGlossiness", "EXT_texture_webp"};

const json& items(const json& j, const char* key) {
  static const json empty = json::array();
  return j.contains(key) && j[key].is_array() ? j[key] : empty;
}

bool is_float_accessor(const json& gltf, const json& index) {
  const size_t i = json_number<size_t>(index, "accessor index");
  const auto& accessors = items(gltf, "accessors");
  return i >= accessors.size() || (json_number_or<int>(accessors[i], "componentType", 5126) == 5126 && !accessors[i].contains("sparse"));
}

bool is_draco(const json& primitive) {
  return primitive.contains("extensions") && primitive["extensions"].contains("KHR_draco_mesh_compression");
}

// A spec-gloss material whose diffuse colour (RGB: the albedo) or texture is not also its
// metal-rough base colour. Exporters that write both (assimp does, for every material, with the
// opacity in the base colour's alpha only) need no conversion: assimp reads the base colour.
bool diffuse_differs_from_base_color(const json& gltf) {
  static const json white = json::array({1.0, 1.0, 1.0, 1.0}), none;
  auto at = [](const json& j, const char* key) -> const json& {
    const auto it = j.is_object() ? j.find(key) : j.end();
    return j.is_object() && it != j.end() ? *it : none;
  };
  auto same_rgb = [](const json& a, const json& b) {  // absent: white
    const json& x = a.is_null() ? white : a;
    const json& y = b.is_null() ? white : b;
    if (!x.is_array() || !y.is_array() || x.size() != 4 || y.size() != 4) return x == y;
    return x[0] == y[0] && x[1] == y[1] && x[2] == y[2];
  };
  for (const auto& m : items(gltf, "materials")) {
    const json& sg = at(at(m, "extensions"), "KHR_materials_pbrSpecularGlossiness");
    if (sg.is_null()) continue;
    const json& pbr = at(m, "pbrMetallicRoughness");
    if (!same_rgb(at(sg, "diffuseFactor"), at(pbr, "baseColorFactor")) ||
        at(at(sg, "diffuseTexture"), "index") != at(at(pbr, "baseColorTexture"), "index"))
      return true;
  }
  return false;
}

// True when assimp would misread the file: a converted extension, a skin, or an attribute that
// is not plain float (core glTF allows normalized integer UVs and colours too).
bool needs_conversion(const json& gltf) {
  for (const auto& name : items(gltf, "extensionsUsed")) {
    if (!name.is_string() || !kConverted.count(name.get<std::string>())) continue;
    if (name.get<std::string>() != "KHR_materials_pbrSpecularGlossiness" || diffuse_differs_from_base_color(gltf)) return true;
  }
  for (const auto& node : items(gltf, "nodes"))
    if (node.is_object() && node.contains("skin")) return true;
  for (const auto& image : items(gltf, "images"))
    if (image.is_object() && !image.contains("uri") && !image.contains("bufferView")) return true;
  for (const auto& mesh : items(gltf, "meshes"))
    for (const auto& p : items(mesh, "primitives")) {
      if (!p.is_object() || is_draco(p) || !p.contains("attributes")) continue;
      for (const auto& [name, index] : p["attributes"].items())
        if (name.rfind("JOINTS_", 0) != 0 && !is_float_accessor(gltf, index)) return true;
    }
  return false;
}

// Every vertex attribute (and morph target) as a float accessor without sparse data; JOINTS
// stay integer (indices, not values). Draco primitives are decoded by assimp itself.
void dequantize_attributes(GltfDocument& doc) {
  std::map<size_t, size_t> converted;
  auto convert = [&](json& attributes) {
    for (auto& [name, index] : attributes.items()) {
      if (name.rfind("JOINTS_", 0) == 0 || is_float_accessor(doc.json, index)) continue;
      const size_t old = json_number<size_t>(index, "accessor index");
      if (!converted.count(old)) {
        const std::string type = doc.json["accessors"][old].at("type");
        converted[old] = add_float_accessor(doc, read_accessor(doc, old), type);
      }
      index = converted[old];
    }
  };
  for (auto& mesh : doc.json["meshes"])
    for (auto& p : mesh["primitives"]) {
      if (is_draco(p)) continue;
      convert(p["attributes"]);
      if (p.contains("targets"))
        for (auto& target : p["targets"]) convert(target);
    }
}

// KHR_materials_pbrSpecularGlossiness: its diffuse factor and texture are the albedo.
void diffuse_as_base_color(GltfDocument& doc) {
  if (!doc.json.contains("materials")) return;
  bool found = false;
  for (auto& m : doc.json["materials"]) {
    if (!m.contains("extensions") || !m["extensions"].contains("KHR_materials_pbrSpecularGlossiness")) continue;
    const json sg = m["extensions"]["KHR_materials_pbrSpecularGlossiness"];
    json& pbr = m["pbrMetallicRoughness"];
    pbr["baseColorFactor"] = sg.value("diffuseFactor", json::array({1.0, 1.0, 1.0, 1.0}));
    if (sg.contains("diffuseTexture")) pbr["baseColorTexture"] = sg["diffuseTexture"];
    else pbr.erase("baseColorTexture");
    m["extensions"].erase("KHR_materials_pbrSpecularGlossiness");
    found = true;
  }
  if (found) doc.notes.push_back("KHR_materials_pbrSpecularGlossiness: diffuse factor and texture read as the base colour");
}

// EXT_texture_webp: the WebP image is the texture's source when it has no other.
void webp_sources(GltfDocument& doc) {
  if (!doc.json.contains("textures")) return;
  for (auto& t : doc.json["textures"])
    if (!t.contains("source") && t.contains("extensions") && t["extensions"].contains("EXT_texture_webp"))
      t["source"] = t["extensions"]["EXT_texture_webp"].value("source", json(0));
}

// An image without data (gltfpack writes `{}` for a texture it could not find) is invalid glTF
// that assimp refuses whole; it gets a name that resolves to no file, so its materials fall
// back to their base colour as for any missing texture.
void name_empty_images(GltfDocument& doc) {
  if (!doc.json.contains("images")) return;
  for (size_t i = 0; i < doc.json["images"].size(); ++i) {
    json& image = doc.json["images"][i];
    if (!image.is_object() || image.contains("uri") || image.contains("bufferView")) continue;
    image["uri"] = "edgebench-image-without-data-" + std::to_string(i);
    doc.notes.push_back("image " + std::to_string(i) + " has no data (no uri, no bufferView): base colour used");
  }
}

// uv' = T R S uv, with rotation counter-clockwise in UV space as the Khronos sample viewer
// and three.js apply it.
std::vector<float> transformed_uvs(std::vector<float> uv, const json& t) {
  const json offset = t.value("offset", json::array({0.0, 0.0})), scale = t.value("scale", json::array({1.0, 1.0}));
  const double r = json_number_or<double>(t, "rotation", 0.0), c = std::cos(r), s = std::sin(r);
  const double sx = scale.at(0), sy = scale.at(1), ox = offset.at(0), oy = offset.at(1);
  for (size_t i = 0; i + 1 < uv.size(); i += 2) {
    const double u = uv[i] * sx, v = uv[i + 1] * sy;
    uv[i] = float(c * u + s * v + ox), uv[i + 1] = float(-s * u + c * v + oy);
  }
  return uv;
}

// The base colour texture's KHR_texture_transform baked into TEXCOORD_0 of every primitive
// that uses the material (the renderer samples set 0); the other textures are not rendered.
void bake_texture_transforms(GltfDocument& doc) {
  if (!doc.json.contains("materials")) return;
  auto& materials = doc.json["materials"];
  std::map<std::pair<size_t, size_t>, size_t> baked;  // (uv accessor, material) -> accessor
  for (auto& mesh : doc.json["meshes"])
    for (auto& p : mesh["primitives"]) {
      if (!p.contains("material")) continue;
      const size_t m = json_number<size_t>(p["material"], "primitive material");
      if (m >= materials.size()) continue;
      const json info = materials[m].value("pbrMetallicRoughness", json::object()).value("baseColorTexture", json::object());
      if (!info.contains("extensions") || !info["extensions"].contains("KHR_texture_transform")) continue;
      const json& t = info["extensions"]["KHR_texture_transform"];
      const std::string set = "TEXCOORD_" + std::to_string(json_number_or<int>(t, "texCoord", json_number_or<int>(info, "texCoord", 0)));
      if (is_draco(p)) {
        doc.notes.push_back("KHR_texture_transform not applied to a Draco-compressed primitive");
        continue;
      }
      if (!p["attributes"].contains(set)) continue;
      const size_t uv = json_number<size_t>(p["attributes"][set], "accessor index");
      if (!baked.count({uv, m})) baked[{uv, m}] = add_float_accessor(doc, transformed_uvs(read_accessor(doc, uv), t), "VEC2");
      p["attributes"]["TEXCOORD_0"] = baked[{uv, m}];
    }
  for (auto& m : materials) {
    if (!m.contains("pbrMetallicRoughness") || !m["pbrMetallicRoughness"].contains("baseColorTexture")) continue;
    json& info = m["pbrMetallicRoughness"]["baseColorTexture"];
    if (info.contains("extensions") && info["extensions"].erase("KHR_texture_transform")) info["texCoord"] = 0;
  }
}

Eigen::Matrix4d local_matrix(const json& node) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (node.contains("matrix")) {
    for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = json_number<double>(node["matrix"].at(i), "node matrix");
    return m;
  }
  const json t = node.value("translation", json::array({0, 0, 0})), r = node.value("rotation", json::array({0, 0, 0, 1}));
  const json s = node.value("scale", json::array({1, 1, 1}));
  Eigen::Affine3d a = Eigen::Translation3d(t.at(0), t.at(1), t.at(2)) *
                      Eigen::Quaterniond(double(r.at(3)), double(r.at(0)), double(r.at(1)), double(r.at(2))).normalized() *
                      Eigen::Scaling(double(s.at(0)), double(s.at(1)), double(s.at(2)));
  return a.matrix();
}

// World matrix of every node (check_gltf_structure has made sure the nodes form a forest).
std::vector<Eigen::Matrix4d> world_matrices(const json& nodes) {
  const size_t n = nodes.size();
  std::vector<long> parent(n, -1);
  for (size_t i = 0; i < n; ++i)
    for (const auto& c : items(nodes[i], "children")) parent[json_number<size_t>(c, "child")] = long(i);
  std::vector<Eigen::Matrix4d> world(n);
  std::vector<bool> done(n, false);
  for (size_t i = 0; i < n; ++i) {
    std::vector<size_t> chain;
    for (long k = long(i); k >= 0 && !done[k]; k = parent[k]) chain.push_back(size_t(k));
    for (auto k = chain.rbegin(); k != chain.rend(); ++k) {
      world[*k] = parent[*k] >= 0 ? Eigen::Matrix4d(world[parent[*k]] * local_matrix(nodes[*k])) : local_matrix(nodes[*k]);
      done[*k] = true;
    }
  }
  return world;
}

// Triangles mesh `m` stands for, at most: per primitive its index (else POSITION) count / 3
// for triangle lists, the count itself for strips, fans and anything else.
uint64_t mesh_faces_at_most(const GltfDocument& doc, const json& m) {
  uint64_t faces = 0;
  for (const auto& p : items(m, "primitives")) {
    const json* counted = nullptr;
    if (p.contains("indices")) counted = &doc.json["accessors"].at(json_number<size_t>(p["indices"], "primitive indices"));
    else if (p.contains("attributes") && p["attributes"].contains("POSITION"))
      counted = &doc.json["accessors"].at(json_number<size_t>(p["attributes"]["POSITION"], "POSITION accessor"));
    if (!counted) continue;
    const uint64_t count = json_number<uint64_t>(counted->at("count"), "accessor count");
    const int mode = p.contains("mode") ? json_number<int>(p["mode"], "primitive mode") : 4;
    faces += std::min<uint64_t>(mode == 4 ? count / 3 : count, uint64_t(1) << 40);  // no overflow: 2^40 is over any cap
  }
  return faces;
}

// EXT_mesh_gpu_instancing: one child node per instance, holding the mesh with the instance's
// TRS (applied in the node's space, as the extension defines). Capped (docs/SECURITY.md): a
// 1.3 KB file of 2^20 tetrahedron instances cost 30-81 s and 2.3 GB in every command, 64
// instances of a 100k-face grid 6.4 M faces that render was still drawing after 240 s.
void expand_instances(GltfDocument& doc) {
  constexpr uint64_t kMaxInstances = 1 << 16;       // in the whole file
  constexpr uint64_t kMaxInstancedFaces = 1 << 22;  // faces of every instance together
  uint64_t instances = 0, instanced_faces = 0;
  const size_t n = doc.json.value("nodes", json::array()).size();
  for (size_t i = 0; i < n; ++i) {
    json& node = doc.json["nodes"][i];
    if (!node.contains("extensions") || !node["extensions"].contains("EXT_mesh_gpu_instancing") || !node.contains("mesh")) continue;
    const json attributes = node["extensions"]["EXT_mesh_gpu_instancing"].value("attributes", json::object());
    std::map<std::string, std::vector<float>> trs;
    size_t count = 0;
    for (const char* key : {"TRANSLATION", "ROTATION", "SCALE"})
      if (attributes.contains(key)) {
        trs[key] = read_accessor(doc, json_number<size_t>(attributes[key], "instance accessor"));
        // Refused as a vertex coordinate is: a NaN or infinite value would reach assimp as null.
        for (size_t e = 0; e < trs[key].size(); ++e)
          if (!std::isfinite(trs[key][e]))
            throw MeshError(std::string("EXT_mesh_gpu_instancing ") + key + " of instance " +
                            std::to_string(e / (std::string(key) == "ROTATION" ? 4 : 3)) + " is not finite");
        count = std::max(count, trs[key].size() / (std::string(key) == "ROTATION" ? 4 : 3));
      }
    instances += count;
    if (instances > kMaxInstances)
      throw MeshError("EXT_mesh_gpu_instancing: " + std::to_string(instances) + " instances in the file, more than 2^16");
    const json& instanced = doc.json["meshes"].at(json_number<size_t>(node["mesh"], "node mesh"));
    const uint64_t faces = std::min<uint64_t>(mesh_faces_at_most(doc, instanced), kMaxInstancedFaces + 1);  // count <= 2^16: no overflow
    instanced_faces += uint64_t(count) * faces;
    if (instanced_faces > kMaxInstancedFaces)
      throw MeshError("EXT_mesh_gpu_instancing: the instances stand for " + std::to_string(instanced_faces) +
                      " faces, more than 2^22");
    auto value = [&](const char* key, size_t k, int c, double fallback) {
      const auto& v = trs[key];
      const size_t width = std::string(key) == "ROTATION" ? 4 : 3;
      return v.size() >= (k + 1) * width ? double(v[k * width + c]) : fallback;
    };
    const json mesh = node["mesh"];
    node.erase("mesh");
    node["extensions"].erase("EXT_mesh_gpu_instancing");
    for (size_t k = 0; k < count; ++k) {
      json instance = {{"mesh", mesh},
                       {"translation", {value("TRANSLATION", k, 0, 0), value("TRANSLATION", k, 1, 0), value("TRANSLATION", k, 2, 0)}},
                       {"rotation", {value("ROTATION", k, 0, 0), value("ROTATION", k, 1, 0), value("ROTATION", k, 2, 0), value("ROTATION", k, 3, 1)}},
                       {"scale", {value("SCALE", k, 0, 1), value("SCALE", k, 1, 1), value("SCALE", k, 2, 1)}}};
      doc.json["nodes"].push_back(instance);
      doc.json["nodes"][i]["children"].push_back(doc.json["nodes"].size() - 1);
    }
  }
}

// One skinned primitive's POSITION (and NORMAL) posed: v' = sum_k w_k J[j_k] v, J = joint
// world matrix x inverse bind matrix, the weights divided by their sum (glTF requires sum 1;
// exporters that keep four of more influences do not renormalize, and viewers such as three.js
// do); JOINTS_n/WEIGHTS_n dropped so assimp sees a plain mesh.
void pose_primitive(GltfDocument& doc, json& p, const std::vector<Eigen::Matrix4d>& joints) {
  json& a = p["attributes"];
  std::vector<std::pair<std::vector<float>, std::vector<float>>> influences;
  for (int set = 0; a.contains("JOINTS_" + std::to_string(set)) && a.contains("WEIGHTS_" + std::to_string(set)); ++set)
    influences.emplace_back(read_accessor(doc, json_number<size_t>(a["JOINTS_" + std::to_string(set)], "JOINTS accessor")),
                            read_accessor(doc, json_number<size_t>(a["WEIGHTS_" + std::to_string(set)], "WEIGHTS accessor")));
  auto pose = [&](const char* name, bool is_normal) {
    if (!a.contains(name)) return;
    std::vector<float> v = read_accessor(doc, json_number<size_t>(a[name], std::string(name) + " accessor"));
    for (size_t i = 0; 3 * i + 2 < v.size(); ++i) {
      Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
      double total = 0;
      for (const auto& [j, w] : influences)
        for (size_t k = 4 * i; k < 4 * i + 4 && k < j.size() && k < w.size(); ++k)
          if (w[k] > 0.0f && j[k] >= 0.0f && j[k] < float(joints.size()))  // NaN and -1 fail too (a float cast would be UB)
            m += double(w[k]) * joints[size_t(j[k])], total += w[k];
      if (total <= 0) continue;  // no influence: left where it is
      m /= total;
      const Eigen::Vector3d x(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
      const Eigen::Vector3d y = is_normal ? Eigen::Vector3d((m.topLeftCorner<3, 3>().inverse().transpose() * x).normalized())
                                          : Eigen::Vector3d(m.topLeftCorner<3, 3>() * x + m.topRightCorner<3, 1>());
      for (int c = 0; c < 3; ++c) v[3 * i + c] = float(y[c]);
    }
    a[name] = add_float_accessor(doc, v, "VEC3");
  };
  pose("POSITION", false), pose("NORMAL", true);
  for (int set = 0; set < 8; ++set) a.erase("JOINTS_" + std::to_string(set)), a.erase("WEIGHTS_" + std::to_string(set));
}

// Skinned meshes in their rest pose: glTF ignores a skinned mesh node's own transform and
// places the vertices by the joints, so the posed copy becomes a root node of the scene.
void pose_skins(GltfDocument& doc) {
  json& nodes = doc.json["nodes"];
  const std::vector<Eigen::Matrix4d> world = world_matrices(nodes);
  const size_t scene = json_number_or<size_t>(doc.json, "scene", 0), n = nodes.size();
  for (size_t i = 0; i < n; ++i) {
    if (!nodes[i].contains("skin") || !nodes[i].contains("mesh")) continue;
    const json& skin = doc.json["skins"].at(json_number<size_t>(nodes[i]["skin"], "node skin"));
    const std::vector<float> ibm = skin.contains("inverseBindMatrices")
                                       ? read_accessor(doc, json_number<size_t>(skin["inverseBindMatrices"], "inverseBindMatrices"))
                                       : std::vector<float>();
    std::vector<Eigen::Matrix4d> joints;
    for (const auto& j : items(skin, "joints")) {
      Eigen::Matrix4d inverse_bind = Eigen::Matrix4d::Identity();
      const size_t k = joints.size();
      if (ibm.size() >= 16 * (k + 1))
        for (int e = 0; e < 16; ++e) inverse_bind(e % 4, e / 4) = ibm[16 * k + e];
      const size_t node = json_number<size_t>(j, "skin joint");
      if (node >= world.size()) throw MeshError("skin joint names node " + std::to_string(node) + " of " + std::to_string(world.size()));
      joints.push_back(world[node] * inverse_bind);
    }
    json mesh = doc.json["meshes"].at(json_number<size_t>(nodes[i]["mesh"], "node mesh"));
    for (auto& p : mesh["primitives"])
      if (!is_draco(p)) pose_primitive(doc, p, joints);
    doc.json["meshes"].push_back(mesh);
    nodes.push_back({{"mesh", doc.json["meshes"].size() - 1}});
    nodes[i].erase("mesh"), nodes[i].erase("skin");
    if (doc.json.contains("scenes") && scene < doc.json["scenes"].size()) doc.json["scenes"][scene]["nodes"].push_back(nodes.size() - 1);
  }
}

void drop_converted_extension_names(json& gltf) {
  for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
    if (!gltf.contains(key)) continue;
    json kept = json::array();
    for (const auto& name : gltf[key])
      if (!name.is_string() || !kConverted.count(name.get<std::string>())) kept.push_back(name);
    gltf[key] = kept;
  }
}

}  // namespace

std::vector<std::string> gltf_notes(const nlohmann::json& gltf) {
  std::vector<std::string> notes;
  for (const auto& name : items(gltf, "extensionsUsed")) {
    const std::string s = name.is_string() ? name.get<std::string>() : "";
    if (s.rfind("KHR_materials_", 0) == 0 && s != "KHR_materials_pbrSpecularGlossiness")
      notes.push_back(s + " ignored (affects shading only)");
    if (s == "KHR_texture_basisu") notes.push_back("KHR_texture_basisu textures not decoded (base colour used)");
  }
  return notes;
}

std::optional<PlainGltf> plain_gltf(const std::string& path, const GltfFile& file) try {
  if (!needs_conversion(file.json)) return std::nullopt;
  GltfDocument doc = read_gltf_buffers(file.json, path, read_glb_bin(path, file));
  {
    decode_meshopt_views(doc);
    diffuse_as_base_color(doc);
    webp_sources(doc);
    name_empty_images(doc);
    if (doc.json.contains("meshes")) dequantize_attributes(doc), bake_texture_transforms(doc);
    if (doc.json.contains("nodes")) expand_instances(doc), pose_skins(doc);
  }
  drop_converted_extension_names(doc.json);
  return PlainGltf{write_glb(doc), std::move(doc.notes)};
} catch (const nlohmann::json::exception& e) {
  throw MeshError(std::string("malformed glTF JSON: ") + e.what());
}

}  // namespace edgebench
