// CSV as RFC 4180 writes it: fields separated by commas, a field holding a comma, quote, CR or
// LF quoted with its quotes doubled; lines end in LF or CRLF. Fields are bytes (no encoding is
// assumed or checked). What manifests, metadata joins and status tables read and write.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace edgebench {

struct CsvRow {
  std::vector<std::string> fields;
  size_t line = 0;  // the line the row starts on (1-based), for messages
};

// Every row of `text` (blank lines skipped). Throws MeshError naming `source` and the line for
// a quote left open or text after a closing quote. Cost: one pass, the fields copied once.
std::vector<CsvRow> parse_csv(std::string_view text, const std::string& source);

// One line: the fields quoted where they must be, then '\n'.
std::string csv_line(const std::vector<std::string>& fields);

}  // namespace edgebench
