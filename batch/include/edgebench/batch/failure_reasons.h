// The end-of-run summary of a failure log (prep, merge, render): how many lines per reason.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace edgebench {

// "stage: reason" with every number written as N, so "too few faces (3 < 20)" and
// "(5 < 20)" count as one reason, and "duplicate of X" as "duplicate of".
std::string failure_reason_class(const std::string& stage, const std::string& reason);

// Reason classes of a failures.jsonl text (one JSON object per line with "stage" and
// "reason"), most frequent first, ties by name. Unparseable lines count as their own class.
std::vector<std::pair<std::string, size_t>> count_failure_reasons(const std::string& jsonl);

}  // namespace edgebench
