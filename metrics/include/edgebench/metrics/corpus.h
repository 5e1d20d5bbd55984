// A corpus of prepared meshes: files found, loaded and prepared in parallel, in a fixed order.
#pragma once
#include <string>
#include <vector>

#include "edgebench/load/load_isolated.h"
#include "edgebench/core/quantize.h"

namespace edgebench {

struct CorpusOptions {
  PrepareOptions prepare;
  size_t min_faces = 1;     // after cleaning and quantization
  size_t max_faces = 4000;
  int threads = 0;          // 0 = all cores
  const MeshLoader* loader = nullptr;  // null: load in this process; the CLI passes helper processes
};

struct CorpusMesh {
  std::string path;
  PreparedMesh mesh;
};

struct SkippedInput {
  std::string path;
  std::string reason;
};

// Expands directories (recursively, files assimp can read, sorted by path) and keeps files
// as given. With `refused`, a file below a folder that is a symlink leading out of it goes
// there instead (symlink_refusal, batch/inputs.h: the rule of every command that reads a
// folder), unless follow_symlinks. Throws MeshError for an input that does not exist, or when
// no file is found.
std::vector<std::string> collect_mesh_files(const std::vector<std::string>& inputs, std::vector<SkippedInput>* refused = nullptr,
                                            bool follow_symlinks = false);

struct Corpus {
  std::vector<CorpusMesh> meshes;      // in input order
  std::vector<SkippedInput> skipped;   // in input order (the CLI appends refused symlinks); meshes + skipped = inputs
};

// Loads and prepares every file (SPEC 1). A file that fails, or falls outside the face range,
// is recorded in `skipped` with the reason; nothing is dropped silently.
Corpus load_corpus(const std::vector<std::string>& files, const CorpusOptions& options);

}  // namespace edgebench
