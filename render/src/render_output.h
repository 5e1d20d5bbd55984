// What marks a folder as render's own: written when a render (or a merge) first takes it.
#pragma once
#include <filesystem>

#include "edgebench/core/text_file.h"

namespace edgebench::render {

constexpr const char* kRenderMarker = ".edgebench-render";

inline void write_render_marker(const std::filesystem::path& folder) {
  write_file_atomically((folder / kRenderMarker).string(), "{\"written_by\": \"edgebench render\"}\n");
}

}  // namespace edgebench::render
