#include "edgebench/load/quantized_mesh_codec.h"

#include <meshoptimizer.h>

#include <cstring>
#include <vector>

namespace edgebench {
namespace {

// "EBQ1", vertices, faces, bins, vertex stream bytes: five little-endian uint32, then the
// vertex stream (x, y, z, 0 as uint16) and the index stream.
constexpr char kMagic[4] = {'E', 'B', 'Q', '1'};
constexpr size_t kHeader = 20;

void put_u32(std::string& out, uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(char((v >> (8 * k)) & 0xff));
}
uint32_t get_u32(std::string_view b, size_t at) {
  uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = v << 8 | uint8_t(b[at + size_t(k)]);
  return v;
}

}  // namespace

std::string encode_quantized_mesh(const QuantizedMesh& m) {
  const size_t V = m.vertex_count(), F = m.face_count();
  std::vector<uint16_t> vertices(4 * V, 0);
  for (size_t v = 0; v < V; ++v) std::memcpy(&vertices[4 * v], &m.coords[3 * v], 3 * sizeof(uint16_t));
  std::vector<unsigned char> vb(meshopt_encodeVertexBufferBound(V, 8)), ib(meshopt_encodeIndexBufferBound(3 * F, V));
  vb.resize(meshopt_encodeVertexBuffer(vb.data(), vb.size(), vertices.data(), V, 8));
  ib.resize(meshopt_encodeIndexBuffer(ib.data(), ib.size(), m.faces.data(), 3 * F));
  std::string out(kMagic, 4);
  put_u32(out, uint32_t(V)), put_u32(out, uint32_t(F)), put_u32(out, uint32_t(m.bins)), put_u32(out, uint32_t(vb.size()));
  out.append(reinterpret_cast<const char*>(vb.data()), vb.size());
  out.append(reinterpret_cast<const char*>(ib.data()), ib.size());
  return out;
}

QuantizedMesh decode_quantized_mesh(std::string_view b, const std::string& what) {
  auto bad = [&](const std::string& why) { return MeshError(what + ": not an encoded quantized mesh (" + why + ")"); };
  if (b.size() < kHeader || std::memcmp(b.data(), kMagic, 4) != 0) throw bad("no EBQ1 header");
  const uint64_t V = get_u32(b, 4), F = get_u32(b, 8), bins = get_u32(b, 12), vertex_bytes = get_u32(b, 16);
  if (vertex_bytes > b.size() - kHeader) throw bad("vertex stream longer than the data");
  const uint64_t index_bytes = b.size() - kHeader - vertex_bytes;
  if (F > index_bytes || V > 3 * F || bins < 2 || bins > 65536) throw bad("counts the data cannot hold");
  QuantizedMesh m;
  m.bins = int(bins);
  std::vector<uint16_t> vertices(4 * V);
  const auto* data = reinterpret_cast<const unsigned char*>(b.data()) + kHeader;
  if (meshopt_decodeVertexBuffer(vertices.data(), V, 8, data, vertex_bytes) != 0) throw bad("vertex stream");
  m.faces.resize(3 * F);
  if (meshopt_decodeIndexBuffer(m.faces.data(), 3 * F, data + vertex_bytes, index_bytes) != 0) throw bad("index stream");
  for (uint32_t i : m.faces)
    if (i >= V) throw bad("a face names a vertex beyond the vertices");
  m.coords.resize(3 * V);
  for (size_t v = 0; v < V; ++v) {
    std::memcpy(&m.coords[3 * v], &vertices[4 * v], 3 * sizeof(uint16_t));
    for (int a = 0; a < 3; ++a)
      if (m.coords[3 * v + size_t(a)] >= bins) throw bad("a coordinate beyond the bins");
  }
  return m;
}

}  // namespace edgebench
