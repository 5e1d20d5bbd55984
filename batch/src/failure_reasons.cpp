#include "edgebench/batch/failure_reasons.h"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unordered_map>

namespace edgebench {

std::string failure_reason_class(const std::string& stage, const std::string& reason) {
  std::string out = stage + ": ";
  const auto digit = [&](size_t i) { return i < reason.size() && std::isdigit(static_cast<unsigned char>(reason[i])); };
  for (size_t i = 0; i < reason.size(); ++i) {
    if (!digit(i)) {
      out += reason[i];
      continue;
    }
    while (digit(i + 1) || (i + 2 < reason.size() && reason[i + 1] == '.' && digit(i + 2))) ++i;
    out += 'N';
  }
  if (const size_t dup = out.find("duplicate of "); dup != std::string::npos) out.resize(dup + 12);
  return out;
}

std::vector<std::pair<std::string, size_t>> count_failure_reasons(const std::string& jsonl) {
  std::unordered_map<std::string, size_t> counts;
  std::istringstream in(jsonl);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    try {
      const auto j = nlohmann::json::parse(line);
      ++counts[failure_reason_class(j.at("stage").get<std::string>(), j.at("reason").get<std::string>())];
    } catch (const nlohmann::json::exception&) {
      ++counts["(a failure-log line that does not parse)"];
    }
  }
  std::vector<std::pair<std::string, size_t>> sorted(counts.begin(), counts.end());
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.second != b.second ? a.second > b.second : a.first < b.first; });
  return sorted;
}

}  // namespace edgebench
