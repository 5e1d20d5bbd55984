#include "edgebench/prep/inputs.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "edgebench/core/load.h"
#include "edgebench/core/mesh.h"

namespace edgebench {
namespace fs = std::filesystem;

namespace {

std::vector<InputItem> scan_folder(const fs::path& root) {
  std::vector<InputItem> items;
  for (const std::string& path : list_mesh_files(root.string()))
    items.push_back({fs::relative(path, root).generic_string(), path});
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
        item.uid = j.contains("uid") ? j["uid"].get<std::string>() : item.path;
      } catch (const nlohmann::json::exception& e) {
        throw MeshError(where + "expected {\"uid\": ..., \"path\": ...}: " + e.what());
      }
    } else {
      const size_t tab = line.find('\t');
      item.path = line.substr(0, tab);
      item.uid = tab == std::string::npos ? item.path : line.substr(tab + 1);
    }
    if (item.path.empty()) throw MeshError(where + "empty path");
    if (fs::path(item.path).is_relative()) item.path = (base / item.path).string();
    items.push_back(item);
  }
  return items;
}

std::optional<size_t> env_number(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return std::nullopt;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v, &end, 10);
  if (*end) throw MeshError(std::string(name) + "=" + v + " is not a number");
  return size_t(n);
}

}  // namespace

std::vector<InputItem> list_inputs(const std::string& input) {
  std::error_code ec;
  if (fs::is_directory(input, ec)) return scan_folder(input);
  if (fs::is_regular_file(input, ec)) return read_manifest(input);
  throw MeshError(input + ": no such folder or manifest");
}

Part resolve_part(std::optional<size_t> index, std::optional<size_t> count) {
  Part p;
  if (!index && !count) {
    if (auto slurm = env_number("SLURM_ARRAY_TASK_ID")) {
      index = *slurm - env_number("SLURM_ARRAY_TASK_MIN").value_or(0);
      count = env_number("SLURM_ARRAY_TASK_COUNT");
    } else if (auto k8s = env_number("JOB_COMPLETION_INDEX")) {
      index = k8s;
      count = env_number("EDGEBENCH_NUM_PARTS");
    }
    if (index && !count) throw MeshError("job array index found but no part count (SLURM_ARRAY_TASK_COUNT or EDGEBENCH_NUM_PARTS)");
  }
  p.index = index.value_or(0);
  p.count = count.value_or(1);
  if (p.count == 0 || p.index >= p.count)
    throw MeshError("part " + std::to_string(p.index) + " of " + std::to_string(p.count) + " does not exist");
  return p;
}

std::pair<size_t, size_t> part_range(size_t n, const Part& part) {
  return {n * part.index / part.count, n * (part.index + 1) / part.count};
}

std::string sample_key(size_t input_index, const std::string& uid, int variant) {
  char prefix[32];
  std::snprintf(prefix, sizeof prefix, "%08zu_", input_index);
  // The end of the uid names the file best; 60 characters keep every member name within the
  // 100 bytes of a plain ustar header.
  std::string key = prefix;
  for (char c : uid.substr(uid.size() > 60 ? uid.size() - 60 : 0))
    key += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return key + "_v" + std::to_string(variant);
}

}  // namespace edgebench
