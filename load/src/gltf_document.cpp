// Buffers, buffer views and accessors of a glTF 2.0 document: reading them (data: URIs, files
// beside the input, meshopt-compressed views) and writing the result back as one GLB.
// Every size comes from an untrusted file: each is checked against the bytes it points into
// before anything is allocated for it.
#include "gltf_document.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "edgebench/load/base64.h"
#include "edgebench/core/json_number.h"
#include "edgebench/core/mesh.h"
#include "edgebench/core/text_file.h"

namespace edgebench {
namespace fs = std::filesystem;
namespace {

// Documented caps (docs/SECURITY.md) on what no bytes of the file stand for: an accessor without a
// bufferView is zeros, a meshopt view decodes to count x byteStride bytes, converted attributes
// are appended. Each is refused before the allocation, so a small file cannot ask for gigabytes
// (a 16 MB meshopt stream decoded until 4.1 GB; a dataless MAT4 accessor took 3 GB).
constexpr uint64_t kMaxDocumentBytes = uint64_t(256) << 20;  // every buffer of the document together, as read and as converted
constexpr uint64_t kMaxDatalessValues = uint64_t(1) << 24;   // floats of an accessor without a bufferView (64 MiB)

uint64_t document_bytes(const GltfDocument& doc) {
  uint64_t total = 0;
  for (const std::string& b : doc.buffers) total += b.size();
  return total;
}

// Refuses `more` bytes when the document would then hold more than kMaxDocumentBytes.
void check_document_room(const GltfDocument& doc, uint64_t more, const std::string& what) {
  const uint64_t held = document_bytes(doc);
  if (more > kMaxDocumentBytes || held > kMaxDocumentBytes - more)
    throw MeshError(what + (more ? " needs " + std::to_string(more) + " bytes" : " hold " + std::to_string(held) + " bytes") +
                    ", beyond the glTF conversion's cap of " + std::to_string(kMaxDocumentBytes >> 20) + " MiB" +
                    (more ? " (" + std::to_string(held) + " held)" : ""));
}

std::string percent_decoded(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uint8_t(uri[i + 1])) && std::isxdigit(uint8_t(uri[i + 2]))) {
      out.push_back(char(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(uri[i]);
    }
  }
  return out;
}

// The first `declared` bytes of a buffer file named by a relative URI, read only when it resolves
// inside the input's folder and holds them (a 72-byte buffer that is an 8 GiB file was read whole).
std::string read_buffer_file(const std::string& uri, const std::string& path, uint64_t declared) {
  const fs::path folder = fs::weakly_canonical(fs::absolute(path)).parent_path();
  const fs::path relative = percent_decoded(uri);
  std::error_code ec;
  const fs::path file = fs::weakly_canonical(folder / relative, ec);
  auto [f, q] = std::mismatch(folder.begin(), folder.end(), file.begin(), file.end());
  if (ec || relative.is_absolute() || f != folder.end() || q == file.end())
    throw MeshError("buffer '" + uri + "' is outside the input's folder (refused)");
  if (!fs::is_regular_file(file, ec)) throw MeshError("buffer file '" + uri + "' does not exist");
  const uintmax_t size = fs::file_size(file, ec);
  if (ec || size < declared)
    throw MeshError("buffer file '" + uri + "' has " + std::to_string(ec ? 0 : size) + " bytes, fewer than its byteLength " + std::to_string(declared));
  if (declared > kMaxDocumentBytes)
    throw MeshError("buffer file '" + uri + "': byteLength " + std::to_string(declared) + " is beyond the glTF conversion's cap of " +
                    std::to_string(kMaxDocumentBytes >> 20) + " MiB");
  std::ifstream in(file, std::ios::binary);
  std::string data(declared, '\0');
  if (!in.read(data.data(), std::streamsize(declared))) throw MeshError("buffer file '" + uri + "': cannot read " + std::to_string(declared) + " bytes");
  return data;
}

// [offset, offset + bytes) of buffer `index`, or MeshError naming `what`.
const char* buffer_range(const GltfDocument& doc, const nlohmann::json& index, uint64_t offset, uint64_t bytes,
                         const std::string& what) {
  const size_t b = json_number<size_t>(index, what + " buffer");
  if (b >= doc.buffers.size()) throw MeshError(what + " names buffer " + std::to_string(b) + " of " + std::to_string(doc.buffers.size()));
  const std::string& data = doc.buffers[b];
  if (offset > data.size() || bytes > data.size() - offset)
    throw MeshError(what + " reads bytes " + std::to_string(offset) + ".." + std::to_string(offset + bytes) + " of buffer " +
                    std::to_string(b) + ", which has " + std::to_string(data.size()));
  return data.data() + offset;
}

struct ViewBytes {
  const char* data;
  uint64_t size, stride;  // stride 0: the view declares none
};

ViewBytes view_bytes(const GltfDocument& doc, const nlohmann::json& index) {
  const size_t v = json_number<size_t>(index, "bufferView");
  const auto& views = doc.json.at("bufferViews");
  if (v >= views.size()) throw MeshError("bufferView " + std::to_string(v) + " does not exist");
  const auto& view = views[v];
  const uint64_t offset = json_number<uint64_t>(view.value("byteOffset", nlohmann::json(0)), "byteOffset");
  const uint64_t size = json_number<uint64_t>(view.at("byteLength"), "byteLength");
  const uint64_t stride = json_number<uint64_t>(view.value("byteStride", nlohmann::json(0)), "byteStride");
  return {buffer_range(doc, view.at("buffer"), offset, size, "bufferView " + std::to_string(v)), size, stride};
}

int component_bytes(int type) {
  switch (type) {
    case 5120: case 5121: return 1;
    case 5122: case 5123: return 2;
    case 5125: case 5126: return 4;
    default: throw MeshError("accessor componentType " + std::to_string(type) + " is not a glTF type");
  }
}

double component_value(const char* p, int type, bool normalized) {
  switch (type) {
    case 5120: { int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
    case 5121: { uint8_t v; std::memcpy(&v, p, 1); return normalized ? v / 255.0 : v; }
    case 5122: { int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
    case 5123: { uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
    case 5125: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    default: { float v; std::memcpy(&v, p, 4); return v; }
  }
}

// Elements [0, count) of `components` each from `view` at `offset`, into out[first..].
void read_elements(const ViewBytes& view, uint64_t offset, uint64_t count, int components, int type, bool normalized,
                   float* out, const std::string& what) {
  const uint64_t element = uint64_t(components) * component_bytes(type);
  const uint64_t stride = view.stride ? view.stride : element;
  if (count > 0 && (offset > view.size || (count - 1) > (view.size - offset) / stride ||
                    element > view.size - offset - (count - 1) * stride))
    throw MeshError(what + " reads past the end of its bufferView");
  for (uint64_t i = 0; i < count; ++i)
    for (int c = 0; c < components; ++c)
      out[i * components + c] = float(component_value(view.data + offset + i * stride + uint64_t(c) * component_bytes(type), type, normalized));
}

// Sparse substitution: values[k] replaces element indices[k].
void apply_sparse(const GltfDocument& doc, const nlohmann::json& sparse, int components, int type, bool normalized,
                  std::vector<float>& out, const std::string& what) {
  const uint64_t count = json_number<uint64_t>(sparse.at("count"), what + " sparse count");
  const uint64_t elements = out.size() / std::max(components, 1);
  if (count > elements) throw MeshError(what + " has more sparse values than elements");
  const auto& ix = sparse.at("indices");
  const int index_type = json_number<int>(ix.at("componentType"), what + " sparse indices componentType");
  if (index_type != 5121 && index_type != 5123 && index_type != 5125) throw MeshError(what + " sparse indices are not unsigned integers");
  std::vector<uint32_t> indices(count);
  const ViewBytes iv = view_bytes(doc, ix.at("bufferView"));
  const uint64_t ioff = json_number<uint64_t>(ix.value("byteOffset", nlohmann::json(0)), "byteOffset");
  const uint64_t ibytes = component_bytes(index_type);
  if (ioff > iv.size || count > (iv.size - ioff) / ibytes) throw MeshError(what + " sparse indices read past their bufferView");
  for (uint64_t k = 0; k < count; ++k) indices[k] = uint32_t(component_value(iv.data + ioff + k * ibytes, index_type, false));
  std::vector<float> values(count * components);
  const auto& vs = sparse.at("values");
  const ViewBytes vv = view_bytes(doc, vs.at("bufferView"));
  read_elements({vv.data, vv.size, 0}, json_number<uint64_t>(vs.value("byteOffset", nlohmann::json(0)), "byteOffset"), count,
                components, type, normalized, values.data(), what + " sparse values");
  for (uint64_t k = 0; k < count; ++k) {
    if (indices[k] >= elements) throw MeshError(what + " sparse index " + std::to_string(indices[k]) + " is out of range");
    std::copy_n(values.begin() + k * components, components, out.begin() + uint64_t(indices[k]) * components);
  }
}

// Appends bytes to the last buffer, which add_float_accessor and the meshopt decoder own
// (created on first use): {buffer, byteOffset} of them.
std::pair<size_t, uint64_t> append_bytes(GltfDocument& doc, const std::string& bytes) {
  check_document_room(doc, bytes.size() + 8, "a converted glTF view");
  if (!doc.json.contains("x_edgebench_buffer")) {
    doc.json["x_edgebench_buffer"] = doc.buffers.size();
    doc.buffers.emplace_back();
    doc.json["buffers"].push_back({{"byteLength", 0}});
  }
  const size_t b = doc.json["x_edgebench_buffer"];
  std::string& data = doc.buffers[b];
  data.resize((data.size() + 7) / 8 * 8, '\0');
  const uint64_t offset = data.size();
  data += bytes;
  return {b, offset};
}

void decode_meshopt_view(GltfDocument& doc, size_t v, const nlohmann::json& m) {
  const std::string what = "bufferView " + std::to_string(v) + " (EXT_meshopt_compression)";
  const uint64_t offset = json_number<uint64_t>(m.value("byteOffset", nlohmann::json(0)), what + " byteOffset");
  const uint64_t size = json_number<uint64_t>(m.at("byteLength"), what + " byteLength");
  const uint64_t stride = json_number<uint64_t>(m.at("byteStride"), what + " byteStride");
  const uint64_t count = json_number<uint64_t>(m.at("count"), what + " count");
  const auto* src = reinterpret_cast<const unsigned char*>(buffer_range(doc, m.at("buffer"), offset, size, what));
  if (stride == 0 || stride > 256 || count > kMaxDocumentBytes / stride) throw MeshError(what + ": count x byteStride out of range");
  check_document_room(doc, 2 * count * stride, what);  // the decoded bytes, then their copy in the document
  std::string out(count * stride, '\0');
  const std::string mode = m.value("mode", std::string("ATTRIBUTES")), filter = m.value("filter", std::string("NONE"));
  // The decoders assert what the extension requires (stride a multiple of 4 for attributes,
  // whole triangles): checked here, so a hostile file is refused instead of aborting.
  int rc = -1;
  if (mode == "ATTRIBUTES" && stride % 4 == 0) rc = meshopt_decodeVertexBuffer(out.data(), count, stride, src, size);
  else if (mode == "TRIANGLES" && (stride == 2 || stride == 4) && count % 3 == 0)
    rc = meshopt_decodeIndexBuffer(out.data(), count, stride, src, size);
  else if (mode == "INDICES" && (stride == 2 || stride == 4)) rc = meshopt_decodeIndexSequence(out.data(), count, stride, src, size);
  else throw MeshError(what + ": mode " + mode + " with byteStride " + std::to_string(stride) + " and count " + std::to_string(count) + " is not defined");
  if (rc != 0) throw MeshError(what + " does not decode (meshoptimizer error " + std::to_string(rc) + ")");
  if (filter == "OCTAHEDRAL" && (stride == 4 || stride == 8)) meshopt_decodeFilterOct(out.data(), count, stride);
  else if (filter == "QUATERNION" && stride == 8) meshopt_decodeFilterQuat(out.data(), count, stride);
  else if (filter == "EXPONENTIAL" && stride % 4 == 0) meshopt_decodeFilterExp(out.data(), count, stride);
  else if (filter != "NONE") throw MeshError(what + ": filter " + filter + " with byteStride " + std::to_string(stride) + " is not defined");
  const auto [buffer, at] = append_bytes(doc, out);
  nlohmann::json& view = doc.json["bufferViews"][v];
  nlohmann::json plain = {{"buffer", buffer}, {"byteOffset", at}, {"byteLength", out.size()}};
  if (view.contains("byteStride")) plain["byteStride"] = view["byteStride"];
  view = plain;
}

}  // namespace

bool is_meshopt_fallback(const nlohmann::json& buffer) {
  for (const char* name : {"EXT_meshopt_compression", "KHR_meshopt_compression"})
    if (buffer.is_object() && buffer.contains("extensions") && buffer["extensions"].contains(name)) return true;
  return false;
}

GltfDocument read_gltf_buffers(nlohmann::json json, const std::string& path, std::string bin) {
  GltfDocument doc;
  doc.json = std::move(json);
  if (!doc.json.contains("buffers")) return doc;
  size_t i = 0;
  for (const auto& b : doc.json.at("buffers")) {
    const std::string uri = b.value("uri", std::string());
    const uint64_t declared = json_number<uint64_t>(b.value("byteLength", nlohmann::json(0)), "buffer byteLength");
    std::string data;
    // A meshopt fallback buffer is read only by views that are decoded instead: its data
    // (gltfpack -cf writes it as a separate file) may be absent.
    std::error_code ec;
    if (is_meshopt_fallback(b) && (uri.empty() || (uri.rfind("data:", 0) != 0 && !fs::exists(fs::path(path).parent_path() / percent_decoded(uri), ec))))
      data.clear();
    else if (uri.empty() && i == 0) data = std::move(bin);
    else if (uri.empty()) throw MeshError("buffer " + std::to_string(i) + " has no data (no uri, not the GLB's BIN chunk)");
    else if (uri.rfind("data:", 0) == 0) {
      const size_t comma = uri.find(',');
      if (comma == std::string::npos || uri.find(";base64") > comma) throw MeshError("buffer " + std::to_string(i) + ": a data: URI that is not base64");
      std::optional<std::string> decoded = base64_decode(std::string_view(uri).substr(comma + 1));
      if (!decoded) throw MeshError("a data: URI holds a character that is not base64");
      data = std::move(*decoded);
    } else {
      data = read_buffer_file(uri, path, declared);
    }
    if (!is_meshopt_fallback(b) && data.size() < declared)
      throw MeshError("buffer " + std::to_string(i) + " declares " + std::to_string(declared) + " bytes but its data has " + std::to_string(data.size()));
    doc.buffers.push_back(std::move(data));
    ++i;
  }
  check_document_room(doc, 0, "the glTF's buffers");
  return doc;
}

void decode_meshopt_views(GltfDocument& doc) {
  if (!doc.json.contains("bufferViews")) return;
  const size_t n = doc.json["bufferViews"].size();
  for (size_t v = 0; v < n; ++v) {
    const nlohmann::json& view = doc.json["bufferViews"][v];
    if (!view.contains("extensions")) continue;
    for (const char* name : {"EXT_meshopt_compression", "KHR_meshopt_compression"})
      if (view["extensions"].contains(name)) {
        decode_meshopt_view(doc, v, nlohmann::json(view["extensions"][name]));
        break;
      }
  }
}

int accessor_components(const std::string& type) {
  static const std::pair<const char*, int> kTypes[] = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                      {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
  for (const auto& [name, n] : kTypes)
    if (type == name) return n;
  throw MeshError("accessor type '" + type + "' is not a glTF type");
}

std::vector<float> read_accessor(const GltfDocument& doc, size_t index) {
  const std::string what = "accessor " + std::to_string(index);
  if (!doc.json.contains("accessors") || index >= doc.json["accessors"].size()) throw MeshError(what + " does not exist");
  const auto& a = doc.json["accessors"][index];
  const uint64_t count = json_number<uint64_t>(a.at("count"), what + " count");
  const int components = accessor_components(a.at("type").get<std::string>());
  const int type = json_number<int>(a.at("componentType"), what + " componentType");
  const bool normalized = a.value("normalized", false);
  if (!a.contains("bufferView") && (count > kMaxDatalessValues / uint64_t(components)))
    throw MeshError(what + " count out of range (no bufferView: " + std::to_string(count) + " elements of zeros, more than " +
                    std::to_string(kMaxDatalessValues) + " values)");
  std::vector<float> out;
  if (a.contains("bufferView")) {
    const ViewBytes view = view_bytes(doc, a["bufferView"]);
    const uint64_t element = uint64_t(components) * component_bytes(type);
    if (count > view.size / element + 1) throw MeshError(what + " reads past the end of its bufferView");
    out.resize(count * components);
    read_elements(view, json_number<uint64_t>(a.value("byteOffset", nlohmann::json(0)), "byteOffset"), count, components, type,
                  normalized, out.data(), what);
  } else {
    out.assign(count * components, 0.0f);
  }
  if (a.contains("sparse")) apply_sparse(doc, a["sparse"], components, type, normalized, out, what);
  return out;
}

size_t add_float_accessor(GltfDocument& doc, const std::vector<float>& values, const std::string& type) {
  const int components = accessor_components(type);
  std::string bytes(values.size() * sizeof(float), '\0');
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());  // an empty vector's data() may be null (fuzz_gltf)
  const auto [buffer, at] = append_bytes(doc, bytes);
  doc.json["bufferViews"].push_back({{"buffer", buffer}, {"byteOffset", at}, {"byteLength", bytes.size()}});
  nlohmann::json a = {{"bufferView", doc.json["bufferViews"].size() - 1}, {"componentType", 5126},
                      {"count", values.size() / components}, {"type", type}};
  if (type == "VEC3" && !values.empty()) {
    std::vector<float> lo(values.begin(), values.begin() + 3), hi = lo;
    for (size_t i = 0; i < values.size(); ++i) lo[i % 3] = std::min(lo[i % 3], values[i]), hi[i % 3] = std::max(hi[i % 3], values[i]);
    a["min"] = lo, a["max"] = hi;
  }
  doc.json["accessors"].push_back(a);
  return doc.json["accessors"].size() - 1;
}

std::string write_glb(const GltfDocument& doc) {
  nlohmann::json json = doc.json;
  json.erase("x_edgebench_buffer");
  std::string bin;
  std::vector<uint64_t> base(doc.buffers.size());
  for (size_t b = 0; b < doc.buffers.size(); ++b) {
    bin.resize((bin.size() + 7) / 8 * 8, '\0');
    base[b] = bin.size();
    bin += doc.buffers[b];
  }
  // Every view is re-pointed, also those no accessor reads: each index is checked here (an
  // unused view naming buffer 1000000 read before the vector, a crash found by fuzzing).
  if (json.contains("bufferViews")) {
    nlohmann::json& views = json["bufferViews"];
    if (!views.is_array()) throw MeshError("bufferViews is not an array");
    for (size_t i = 0; i < views.size(); ++i) {
      nlohmann::json& view = views[i];
      const std::string what = "bufferViews[" + std::to_string(i) + "]";
      if (!view.is_object() || !view.contains("buffer")) throw MeshError(what + " names no buffer");
      const size_t b = json_number<size_t>(view["buffer"], what + " buffer");
      if (b >= base.size()) throw MeshError(what + " names buffer " + std::to_string(b) + " of " + std::to_string(base.size()));
      const uint64_t offset = view.contains("byteOffset") ? json_number<uint64_t>(view["byteOffset"], what + " byteOffset") : 0;
      if (offset > doc.buffers[b].size()) throw MeshError(what + " starts at byte " + std::to_string(offset) + " of buffer " +
                                                          std::to_string(b) + ", which has " + std::to_string(doc.buffers[b].size()));
      view["buffer"] = 0;
      view["byteOffset"] = base[b] + offset;
    }
  }
  bin.resize((bin.size() + 3) / 4 * 4, '\0');
  json["buffers"] = nlohmann::json::array({{{"byteLength", bin.size()}}});
  std::string text = json.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  auto le32 = [](std::string& s, uint64_t v) {
    const uint32_t x = uint32_t(v);
    s.append(reinterpret_cast<const char*>(&x), 4);
  };
  std::string glb = "glTF";
  le32(glb, 2), le32(glb, 12 + 8 + text.size() + 8 + bin.size());
  le32(glb, text.size()), glb += "JSON", glb += text;
  le32(glb, bin.size()), glb.append("BIN\0", 4), glb += bin;
  return glb;
}

}  // namespace edgebench
