// Manifests: text lines (PATH or PATH<TAB>UID), JSON Lines, and CSV with a header (TRELLIS's
// metadata.csv among them). Fields besides uid and path are the input's metadata, unchanged.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "edgebench/batch/csv.h"
#include "edgebench/batch/path_text.h"
#include "edgebench/core/mesh.h"
#include "edgebench/core/text_file.h"
#include "input_sources.h"

namespace edgebench::inputs {
namespace fs = std::filesystem;
namespace {

// No uid given: the path as written when relative (below the manifest, as a folder's uids are
// below the folder), the file name when absolute (as for a single mesh file), so one file has
// one uid whichever way it is listed.
void finish_item(InputItem& item, const fs::path& base) {
  if (item.uid.empty()) item.uid = fs::path(item.path).is_absolute() ? fs::path(item.path).filename().string() : item.path;
  if (!item.path.empty() && fs::path(item.path).is_relative()) item.path = (base / item.path).string();
}

InputList read_lines(const fs::path& manifest, bool jsonl) {
  std::ifstream in(manifest, std::ios::binary);
  if (!in) throw MeshError(manifest.string() + ": cannot open manifest");
  InputList list;
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = manifest.string() + ":" + std::to_string(number) + ": ";
    InputItem item;
    if (jsonl) {
      try {
        const auto j = nlohmann::ordered_json::parse(line);
        item.path = j.at("path").get<std::string>();
        if (j.contains("uid")) item.uid = j["uid"].get<std::string>();
        nlohmann::ordered_json metadata = nlohmann::ordered_json::object();
        for (const auto& [key, value] : j.items())
          if (key != "uid" && key != "path") metadata[key] = value, add_column(list.columns, key);
        if (!metadata.empty()) item.metadata = metadata.dump();
      } catch (const nlohmann::json::exception& e) {
        throw MeshError(where + "expected {\"uid\": ..., \"path\": ...}: " + e.what());
      }
    } else {
      const size_t tab = line.find('\t');
      item.path = line.substr(0, tab);
      if (tab != std::string::npos) item.uid = line.substr(tab + 1);
    }
    if (item.path.empty()) throw MeshError(where + "empty path");
    finish_item(item, manifest.parent_path());
    list.items.push_back(std::move(item));
  }
  return list;
}

size_t column_index(const std::vector<std::string>& header, const std::string& name) {
  return size_t(std::find(header.begin(), header.end(), name) - header.begin());
}

// The header names the columns; `path` (or TRELLIS's `local_path`) is required, `uid` (or
// TRELLIS's `sha256`) optional. Every field stays a string as written.
InputList read_csv(const fs::path& manifest) {
  const std::vector<CsvRow> rows = parse_csv(read_whole_file(manifest.string()), manifest.string());
  InputList list;
  list.csv = true;
  if (rows.empty()) return list;
  const std::vector<std::string>& header = rows[0].fields;
  size_t path_at = column_index(header, "path"), uid_at = column_index(header, "uid");
  const bool trellis = path_at == header.size() && column_index(header, "local_path") < header.size();
  if (trellis) {
    path_at = column_index(header, "local_path");
    if (uid_at == header.size()) uid_at = column_index(header, "sha256");
    list.adapter = "trellis";
  }
  if (path_at == header.size())
    throw MeshError(manifest.string() + ":1: a CSV manifest needs a header with a `path` column (or TRELLIS's `local_path`)");
  for (size_t k = 0; k < header.size(); ++k)
    if (header[k] != "uid" && header[k] != "path") add_column(list.columns, header[k]);
  for (size_t r = 1; r < rows.size(); ++r) {
    const CsvRow& row = rows[r];
    const std::string where = manifest.string() + ":" + std::to_string(row.line) + ": ";
    if (row.fields.size() != header.size())
      throw MeshError(where + std::to_string(row.fields.size()) + " fields where the header has " + std::to_string(header.size()));
    InputItem item;
    item.path = row.fields[path_at];
    if (uid_at < header.size()) item.uid = row.fields[uid_at];
    nlohmann::ordered_json metadata = nlohmann::ordered_json::object();
    for (size_t k = 0; k < header.size(); ++k)
      if (header[k] != "uid" && header[k] != "path")  // JSON is UTF-8: other bytes become \xHH text
        metadata[header[k]] = is_valid_utf8(row.fields[k]) ? row.fields[k] : printable_name(row.fields[k]);
    item.metadata = metadata.dump();
    if (item.path.empty()) {
      if (!trellis) throw MeshError(where + "empty path");
      // TRELLIS's table lists every object; those not downloaded have no local_path.
      item.refusal = "no local_path in the TRELLIS table (the object was not downloaded)";
      if (item.uid.empty()) throw MeshError(where + "neither local_path nor sha256");
    }
    finish_item(item, manifest.parent_path());
    list.items.push_back(std::move(item));
  }
  return list;
}

}  // namespace

InputList read_manifest(const fs::path& manifest) {
  const std::string ext = lower_extension(manifest.string());
  if (ext == ".csv") return read_csv(manifest);
  return read_lines(manifest, ext == ".jsonl");
}

}  // namespace edgebench::inputs
