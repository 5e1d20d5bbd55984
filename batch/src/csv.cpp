#include "edgebench/batch/csv.h"

#include "edgebench/core/mesh.h"

namespace edgebench {

std::vector<CsvRow> parse_csv(std::string_view text, const std::string& source) {
  std::vector<CsvRow> rows;
  size_t i = 0, line = 1;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // a UTF-8 byte-order mark, as spreadsheets write
  while (i < text.size()) {
    CsvRow row;
    row.line = line;
    std::string field;
    bool quoted = false, after_quote = false;
    for (;; ++i) {
      if (i == text.size()) {
        if (quoted) throw MeshError(source + ":" + std::to_string(row.line) + ": a quoted field is not closed");
        row.fields.push_back(std::move(field));
        break;
      }
      const char c = text[i];
      if (quoted) {
        if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') field += '"', ++i;
        else if (c == '"') quoted = false, after_quote = true;
        else field += c, line += c == '\n';
        continue;
      }
      if (c == ',') {
        row.fields.push_back(std::move(field));
        field.clear(), after_quote = false;
      } else if (c == '\n' || (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n')) {
        i += c == '\r' ? 2 : 1, ++line;
        row.fields.push_back(std::move(field));
        break;
      } else if (after_quote) {
        throw MeshError(source + ":" + std::to_string(line) + ": text after a quoted field's closing quote");
      } else if (c == '"' && field.empty()) {
        quoted = true;
      } else {
        field += c;
      }
    }
    if (!(row.fields.size() == 1 && row.fields[0].empty())) rows.push_back(std::move(row));
  }
  return rows;
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string out;
  for (size_t k = 0; k < fields.size(); ++k) {
    if (k) out += ',';
    const std::string& f = fields[k];
    if (f.find_first_of(",\"\r\n") == std::string::npos) {
      out += f;
      continue;
    }
    out += '"';
    for (char c : f) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    out += '"';
  }
  return out + "\n";
}

}  // namespace edgebench
