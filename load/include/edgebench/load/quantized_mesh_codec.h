// A quantized mesh as compact bytes (meshoptimizer's vertex and index codecs): what prep keeps
// of each sample for near-duplicate checks across resumes, merges and `dedupe_against` runs.
// Lossless up to the rotation of a face's corners (the winding is kept); about 3-5 bytes per
// face for corpus meshes.
#pragma once
#include <string>
#include <string_view>

#include "edgebench/core/mesh.h"

namespace edgebench {

// Cost: O(V + F).
std::string encode_quantized_mesh(const QuantizedMesh& mesh);
// Throws MeshError (naming `what`) when the bytes are not such an encoding: the counts in the
// header are checked against the bytes present before anything is allocated (a face takes at
// least one byte of the index stream, a vertex belongs to some face).
QuantizedMesh decode_quantized_mesh(std::string_view bytes, const std::string& what);

}  // namespace edgebench
