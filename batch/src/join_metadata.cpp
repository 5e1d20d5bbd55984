// --metadata tables joined into the inputs by uid: a CSV with a header holding `uid` (TRELLIS
// style tables, any columns), Cap3D's caption file (`uid,caption` rows without a header), or JSON
// Lines with "uid". Only rows of listed uids are kept, so a table of 800k captions joined into
// a few thousand inputs costs its parse, not its size in memory.
#include <fstream>
#include <algorithm>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "edgebench/batch/csv.h"
#include "edgebench/batch/path_text.h"
#include "edgebench/core/mesh.h"
#include "edgebench/core/text_file.h"
#include "input_sources.h"

namespace edgebench::inputs {
namespace {

using Rows = std::unordered_map<std::string, nlohmann::ordered_json>;

std::string as_utf8(const std::string& s) { return is_valid_utf8(s) ? s : printable_name(s); }

void read_csv_table(const std::string& file, const std::unordered_map<std::string, size_t>& wanted, Rows& rows,
                    std::vector<std::string>& columns) {
  const std::vector<CsvRow> table = parse_csv(read_whole_file(file), file);
  if (table.empty()) return;
  std::vector<std::string> header = table[0].fields;
  size_t first = 1;
  size_t uid_at = size_t(std::find(header.begin(), header.end(), "uid") - header.begin());
  if (uid_at == header.size()) {
    if (header.size() != 2)
      throw MeshError(file + ":1: a metadata table needs a header with a `uid` column (or two columns uid,caption as Cap3D's)");
    header = {"uid", "caption"}, uid_at = 0, first = 0;  // Cap3D: no header row
  }
  for (size_t k = 0; k < header.size(); ++k)
    if (k != uid_at) add_column(columns, header[k]);
  for (size_t r = first; r < table.size(); ++r) {
    const CsvRow& row = table[r];
    if (row.fields.size() != header.size())
      throw MeshError(file + ":" + std::to_string(row.line) + ": " + std::to_string(row.fields.size()) + " fields where there are " +
                      std::to_string(header.size()) + " columns");
    if (!wanted.count(row.fields[uid_at])) continue;
    nlohmann::ordered_json& j = rows[row.fields[uid_at]];
    for (size_t k = 0; k < header.size(); ++k)
      if (k != uid_at) j[header[k]] = as_utf8(row.fields[k]);
  }
}

void read_jsonl_table(const std::string& file, const std::unordered_map<std::string, size_t>& wanted, Rows& rows,
                      std::vector<std::string>& columns) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MeshError(file + ": cannot open metadata table");
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::ordered_json j;
    try {
      j = nlohmann::ordered_json::parse(line);
      if (!j.is_object() || !j.contains("uid") || !j["uid"].is_string()) throw std::runtime_error("");
    } catch (const std::exception&) {
      throw MeshError(file + ":" + std::to_string(number) + ": expected a JSON object with a string \"uid\"");
    }
    const std::string uid = j["uid"].get<std::string>();
    for (const auto& [key, value] : j.items())
      if (key != "uid") add_column(columns, key);
    if (!wanted.count(uid)) continue;
    nlohmann::ordered_json& row = rows[uid];
    for (const auto& [key, value] : j.items())
      if (key != "uid") row[key] = value;
  }
}

}  // namespace

void join_metadata(const std::vector<std::string>& tables, std::vector<InputItem>& items, std::vector<std::string>& columns) {
  std::unordered_map<std::string, size_t> wanted;
  for (size_t i = 0; i < items.size(); ++i) wanted.emplace(items[i].uid, i);
  for (const std::string& table : tables) {
    Rows rows;
    if (lower_extension(table) == ".jsonl") read_jsonl_table(table, wanted, rows, columns);
    else if (lower_extension(table) == ".csv") read_csv_table(table, wanted, rows, columns);
    else throw MeshError(table + ": a metadata table is .csv or .jsonl");
    for (InputItem& item : items) {
      const auto row = rows.find(item.uid);
      if (row == rows.end()) continue;
      nlohmann::ordered_json metadata = item.metadata.empty() ? nlohmann::ordered_json::object() : nlohmann::ordered_json::parse(item.metadata);
      for (const auto& [key, value] : row->second.items()) metadata[key] = value;
      item.metadata = metadata.dump();
    }
  }
}

}  // namespace edgebench::inputs
