// `edgebench report compare`: today's figures against a stored baseline, with rules that say per
// field which direction is better and how much change is tolerated. Made for CI gates.
#pragma once
#include <string>

namespace edgebench {

struct CompareResult {
  int exit_code = 0;     // 0: every rule holds, 1: a rule is broken, 2: bad input
  std::string markdown;  // fits a CI job summary
  std::string json;
};

// Rules (JSON): {"rules": [{"path": "tokenizers.*.compression_ratio_mean", "better": "lower",
// "relative": 0.01}, {"path": "...", "better": "higher", "absolute": 0.0}]}. `*` matches every key
// at its level; a field missing from the baseline or the current file is bad input. With an
// empty rules text the defaults for this suite's outputs are used (docs/REPORTS.md).
CompareResult compare_json_reports(const std::string& baseline_text, const std::string& current_text,
                                   const std::string& rules_text);

// Reads the files; unreadable files give exit code 2 with the reason.
CompareResult compare_report_files(const std::string& baseline, const std::string& current, const std::string& rules);

}  // namespace edgebench
