#include "edgebench/metrics/corpus.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>

#include "edgebench/batch/inputs.h"
#include "edgebench/load/load.h"

namespace edgebench {
namespace fs = std::filesystem;

std::vector<std::string> collect_mesh_files(const std::vector<std::string>& inputs, std::vector<SkippedInput>* refused,
                                            bool follow_symlinks) {
  std::vector<std::string> files;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      for (std::string& path : list_mesh_files(input)) {
        std::string why = refused && !follow_symlinks ? symlink_refusal(input, path) : "";
        if (why.empty()) files.push_back(std::move(path));
        else refused->push_back({std::move(path), std::move(why)});
      }
    } else if (fs::exists(input, ec)) {
      files.push_back(input);
    } else {
      throw MeshError(input + ": no such file or directory");
    }
  }
  if (files.empty() && (!refused || refused->empty())) {
    std::string named;
    for (const std::string& input : inputs) named += (named.empty() ? "" : ", ") + input;
    throw MeshError(named + ": no mesh file (nothing to do)");
  }
  return files;
}

Corpus load_corpus(const std::vector<std::string>& files, const CorpusOptions& options) {
  struct Slot {
    std::optional<PreparedMesh> mesh;
    std::string error;
  };
  std::vector<Slot> slots(files.size());
  std::unique_ptr<tbb::global_control> limit;
  if (options.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, options.threads);
  tbb::parallel_for(size_t(0), files.size(), [&](size_t i) {
    try {
      const LoadOptions load{.keep_attributes = false};
      PreparedMesh m = prepare_mesh(options.loader ? options.loader->load(files[i], load) : load_mesh(files[i], load), options.prepare);
      const size_t f = m.quantized.face_count();
      if (f < options.min_faces)
        slots[i].error = "too few faces after cleaning (" + std::to_string(f) + " < " + std::to_string(options.min_faces) + ")";
      else if (f > options.max_faces)
        slots[i].error = "too many faces after cleaning (" + std::to_string(f) + " > " + std::to_string(options.max_faces) + ")";
      else
        slots[i].mesh = std::move(m);
    } catch (const std::exception& e) {
      slots[i].error = reason_without_path(e.what(), files[i]);
    }
  });
  Corpus corpus;
  for (size_t i = 0; i < files.size(); ++i) {
    if (slots[i].mesh) corpus.meshes.push_back({files[i], std::move(*slots[i].mesh)});
    else corpus.skipped.push_back({files[i], slots[i].error});
  }
  return corpus;
}

}  // namespace edgebench
