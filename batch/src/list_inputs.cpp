#include "edgebench/batch/inputs.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "edgebench/load/load.h"
#include "edgebench/core/mesh.h"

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

namespace {

void refuse_symlinks_leaving(const fs::path& root, std::vector<InputItem>& items) {
  for (InputItem& item : items) item.refusal = symlink_refusal(root.string(), item.path);
}

std::vector<InputItem> scan_folder(const fs::path& root) {
  // Lexical: the scan yields root / relative, and fs::relative would resolve both on disk
  // (a dozen system calls per file).
  fs::path base = root.lexically_normal();
  if (!base.has_filename()) base = base.parent_path();  // "dir/" -> "dir"
  std::vector<InputItem> items;
  for (const std::string& path : list_mesh_files(root.string()))
    items.push_back({fs::path(path).lexically_normal().lexically_relative(base).generic_string(), path, {}});
  return items;
}

std::vector<InputItem> read_manifest(const fs::path& manifest) {
  std::ifstream in(manifest);
  if (!in) throw MeshError(manifest.string() + ": cannot open manifest");
  const bool jsonl = manifest.extension() == ".jsonl";
  const fs::path base = manifest.parent_path();
  std::vector<InputItem> items;
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const std::string where = manifest.string() + ":" + std::to_string(number) + ": ";
    InputItem item;
    if (jsonl) {
      try {
        const auto j = nlohmann::json::parse(line);
        item.path = j.at("path").get<std::string>();
        if (j.contains("uid")) item.uid = j["uid"].get<std::string>();
      } catch (const nlohmann::json::exception& e) {
        throw MeshError(where + "expected {\"uid\": ..., \"path\": ...}: " + e.what());
      }
    } else {
      const size_t tab = line.find('\t');
      item.path = line.substr(0, tab);
      if (tab != std::string::npos) item.uid = line.substr(tab + 1);
    }
    if (item.path.empty()) throw MeshError(where + "empty path");
    // No uid given: the path as written when relative (below the manifest, as a folder's uids
    // are below the folder), the file name when absolute (as for a single mesh file), so one
    // file has one uid whichever way it is listed.
    if (item.uid.empty()) item.uid = fs::path(item.path).is_absolute() ? fs::path(item.path).filename().string() : item.path;
    if (fs::path(item.path).is_relative()) item.path = (base / item.path).string();
    items.push_back(item);
  }
  return items;
}

}  // namespace

std::vector<InputItem> list_inputs(const std::string& input, const ListOptions& options) {
  std::error_code ec;
  if (fs::is_directory(input, ec)) {
    std::vector<InputItem> items = scan_folder(input);
    if (items.empty()) throw MeshError(input + ": no mesh file in this folder (nothing to do)");
    if (!options.follow_symlinks) refuse_symlinks_leaving(input, items);
    return items;
  }
  if (fs::is_regular_file(input, ec) && is_mesh_file_for_scan(input))
    return {{fs::path(input).filename().string(), input, {}}};
  if (fs::is_regular_file(input, ec)) {
    std::vector<InputItem> items = read_manifest(input);
    if (items.empty()) throw MeshError(input + ": the manifest lists no input (nothing to do)");
    return items;
  }
  throw MeshError(input + ": no such folder, manifest or mesh file");
}

}  // namespace edgebench
