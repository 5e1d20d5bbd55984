// The layout the `objaverse` package downloads into (~/.objaverse/hf-objaverse-v1):
//   object-paths.json.gz   {"UID": "glbs/000-000/UID.glb", ...} for every object (~800k)
//   glbs/GROUP/UID.glb     the downloaded objects
//   metadata/GROUP.json.gz {"UID": {Sketchfab's annotation: name, license, tags, ...}, ...}
// The uid of a scanned file is the one object-paths.json.gz gives its path; its metadata is its
// annotation, with tags and categories as lists of their names, `user` as the user name, and
// the thumbnail and archive listings (URLs of images and downloads) left out.
#include <algorithm>
#include <nlohmann/json.hpp>
#include <unordered_map>
#include <unordered_set>

#include "edgebench/core/mesh.h"
#include "input_sources.h"

namespace edgebench::inputs {
namespace fs = std::filesystem;
namespace {

constexpr uint64_t kMaxIndexBytes = 4ull << 30;  // object-paths.json.gz of Objaverse 1.0: ~60 MB of JSON

// Reads {"uid": "path", ...} keeping only the paths in `wanted` (a full parse of 800k entries
// would hold ~10x the text in memory).
struct ObjectPaths : nlohmann::json_sax<nlohmann::json> {
  const std::unordered_set<std::string>& wanted;
  std::unordered_map<std::string, std::string> uid_of_path;
  std::string last_key;
  int depth = 0;
  explicit ObjectPaths(const std::unordered_set<std::string>& w) : wanted(w) {}
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t& value) override {
    if (depth == 1 && wanted.count(value)) uid_of_path.emplace(value, last_key);
    return true;
  }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return ++depth, true; }
  bool key(string_t& k) override {
    if (depth == 1) last_key = k;
    return true;
  }
  bool end_object() override { return --depth, true; }
  bool start_array(std::size_t) override { return ++depth, true; }
  bool end_array() override { return --depth, true; }
  bool parse_error(std::size_t at, const std::string&, const nlohmann::detail::exception& e) override {
    throw MeshError("object-paths.json.gz: not JSON at byte " + std::to_string(at) + " (" + e.what() + ")");
  }
};

nlohmann::ordered_json names_of(const nlohmann::json& list) {
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  if (list.is_array())
    for (const auto& x : list)
      if (x.is_object() && x.contains("name")) names.push_back(nlohmann::ordered_json(x["name"]));
  return names;
}

nlohmann::ordered_json annotation_fields(const nlohmann::json& a) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& [key, value] : a.items()) {
    if (key == "uid" || key == "thumbnails" || key == "archives") continue;
    if (key == "tags" || key == "categories") out[key] = names_of(value);
    else if (key == "user") out[key] = value.is_object() ? value.value("username", nlohmann::json()) : value;
    else out[key] = value;
  }
  return out;
}

}  // namespace

std::optional<fs::path> objaverse_root(const fs::path& folder) {
  std::error_code ec;
  fs::path f = folder.lexically_normal();
  if (!f.has_filename()) f = f.parent_path();
  if (fs::is_regular_file(f / "object-paths.json.gz", ec)) return f;
  if (f.filename() == "glbs" && fs::is_regular_file(f.parent_path() / "object-paths.json.gz", ec)) return f.parent_path();
  return std::nullopt;
}

void apply_objaverse_layout(const fs::path& root, std::vector<InputItem>& items, std::vector<std::string>& columns) {
  fs::path base = root.lexically_normal();
  if (!base.has_filename()) base = base.parent_path();
  std::vector<std::string> relative(items.size());
  std::unordered_set<std::string> wanted;
  for (size_t i = 0; i < items.size(); ++i)
    wanted.insert(relative[i] = fs::path(items[i].path).lexically_normal().lexically_relative(base).generic_string());
  const std::string index_file = (base / "object-paths.json.gz").string();
  ObjectPaths paths(wanted);
  try {
    nlohmann::json::sax_parse(read_decompressed(index_file, kMaxIndexBytes), &paths);
  } catch (const MeshError& e) {
    throw MeshError(index_file + ": " + e.what());
  }
  // Annotations per group (metadata/000-000.json.gz), read once for the uids found in it.
  std::unordered_map<std::string, std::vector<size_t>> by_group;
  for (size_t i = 0; i < items.size(); ++i) {
    const auto found = paths.uid_of_path.find(relative[i]);
    if (found == paths.uid_of_path.end()) continue;  // not an object of the index: the folder's uid
    items[i].uid = found->second;
    const fs::path rel(relative[i]);
    if (std::distance(rel.begin(), rel.end()) == 3) by_group[std::next(rel.begin())->string()].push_back(i);
  }
  std::vector<std::string> groups;
  for (const auto& [group, members] : by_group) groups.push_back(group);
  std::sort(groups.begin(), groups.end());  // column order must not depend on hashing
  for (const std::string& group : groups) {
    const fs::path file = base / "metadata" / (group + ".json.gz");
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) continue;
    nlohmann::json annotations;
    try {
      annotations = nlohmann::json::parse(read_decompressed(file.string(), kMaxIndexBytes));
    } catch (const nlohmann::json::exception& e) {
      throw MeshError(file.string() + ": not JSON (" + e.what() + ")");
    }
    if (!annotations.is_object()) throw MeshError(file.string() + ": expected {\"UID\": {...}, ...}");
    for (size_t i : by_group[group]) {
      const auto a = annotations.find(items[i].uid);
      if (a == annotations.end() || !a->is_object()) continue;
      const nlohmann::ordered_json fields = annotation_fields(*a);
      for (const auto& [key, value] : fields.items()) add_column(columns, key);
      items[i].metadata = fields.dump();
    }
  }
}

}  // namespace edgebench::inputs
