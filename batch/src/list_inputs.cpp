#include "edgebench/batch/inputs.h"

#include <algorithm>
#include <filesystem>

#include "edgebench/core/mesh.h"
#include "edgebench/load/load.h"
#include "input_sources.h"

namespace edgebench {
namespace fs = std::filesystem;

// One lstat per file; a resolve only for the (rare) symlinks.
std::string symlink_refusal(const std::string& folder, const std::string& path) {
  std::error_code ec;
  if (!fs::is_symlink(path, ec)) return "";
  const fs::path inside = fs::weakly_canonical(folder, ec);
  const fs::path target = fs::weakly_canonical(path, ec);
  const fs::path rel = target.lexically_relative(inside);
  if (ec || rel.empty() || *rel.begin() == "..")
    return "a symlink leading out of the input folder (to " + target.string() + "); --follow-symlinks allows it";
  return "";
}

namespace inputs {

void add_column(std::vector<std::string>& columns, const std::string& name) {
  if (std::find(columns.begin(), columns.end(), name) == columns.end()) columns.push_back(name);
}

std::vector<InputItem> scan_folder(const fs::path& root) {
  // Lexical: the scan yields root / relative, and fs::relative would resolve both on disk
  // (a dozen system calls per file).
  fs::path base = root.lexically_normal();
  if (!base.has_filename()) base = base.parent_path();  // "dir/" -> "dir"
  std::vector<InputItem> items;
  for (const std::string& path : list_mesh_files(root.string()))
    items.push_back({fs::path(path).lexically_normal().lexically_relative(base).generic_string(), path, {}, {}, {}});
  return items;
}

}  // namespace inputs

namespace {

InputList list_folder(const std::string& input, const ListOptions& options) {
  InputList list;
  list.items = inputs::scan_folder(input);
  if (list.items.empty()) throw MeshError(input + ": no mesh file in this folder (nothing to do)");
  if (!options.follow_symlinks)
    for (InputItem& item : list.items) item.refusal = symlink_refusal(input, item.path);
  if (const auto root = inputs::objaverse_root(input)) {
    inputs::apply_objaverse_layout(*root, list.items, list.columns);
    list.adapter = "objaverse";
  }
  return list;
}

std::string kind_refusal(const std::string& input, const inputs::Sniffed& s) {
  const std::string what = s.kind == inputs::FileKind::kCompressed ? "a " + s.what + "-compressed file"
                           : s.kind == inputs::FileKind::kArchive  ? "a " + s.what + " archive, a format edgebench does not read"
                                                                   : "a binary file (" + s.what + ")";
  return input + ": " + what + ", not a mesh, a manifest (text, .jsonl, .csv), an archive (tar, tar.gz, zip) or "
         "object-paths.json.gz of an objaverse download: give one of those";
}

}  // namespace

InputList list_input_table(const std::string& input, const ListOptions& options) {
  std::error_code ec;
  InputList list;
  if (fs::is_directory(input, ec)) {
    list = list_folder(input, options);
  } else if (fs::is_regular_file(input, ec) && is_mesh_file_for_scan(input)) {
    list.items = {{fs::path(input).filename().string(), input, {}, {}, {}}};
  } else if (fs::is_regular_file(input, ec)) {
    const inputs::Sniffed sniffed = inputs::sniff_file(input);
    if (sniffed.kind == inputs::FileKind::kArchive && (sniffed.what == "tar" || sniffed.what == "zip")) {
      list = inputs::list_archive(input, options);
    } else if (sniffed.kind == inputs::FileKind::kCompressed && fs::path(input).filename() == "object-paths.json.gz") {
      list = list_folder(fs::path(input).parent_path().empty() ? "." : fs::path(input).parent_path().string(), options);
    } else if (sniffed.kind != inputs::FileKind::kText) {
      throw MeshError(kind_refusal(input, sniffed));
    } else {
      list = inputs::read_manifest(input);
      if (list.items.empty()) throw MeshError(input + ": the manifest lists no input (nothing to do)");
    }
  } else {
    throw MeshError(input + ": no such folder, manifest, archive or mesh file");
  }
  if (!options.metadata_files.empty()) inputs::join_metadata(options.metadata_files, list.items, list.columns);
  return list;
}

std::vector<InputItem> list_inputs(const std::string& input, const ListOptions& options) {
  InputList list = list_input_table(input, options);
  if (list.extracted) throw MeshError(input + ": an archive; its members are listed by list_input_table, which keeps them");
  return std::move(list.items);
}

}  // namespace edgebench
