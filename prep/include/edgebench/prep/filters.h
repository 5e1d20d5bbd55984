// prep's `filters`: rules on an input's metadata and names (checked before it is loaded, so a
// dropped input costs nothing) and on what prep measures (checked after cleaning and orient).
// A dropped input is a failure-log line with stage `filter` naming the rule. docs/PREP.md,
// "Filters"; docs/examples/edgerunner_filter.toml writes a filter in the manner of the paper's.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "edgebench/batch/inputs.h"

namespace edgebench {

struct FilterRule {
  // Exactly one of the two: a metadata field (or `uid`, `path`, `file_name`), or a measure.
  std::string field;
  std::string measure;  // one of kFilterMeasures
  std::vector<std::string> in;       // the value (or an element of a list value) is one of these
  std::optional<double> min, max;    // numeric bounds, inclusive; text must read as a number
  std::vector<std::string> include;  // PCRE2 patterns: at least one must match (anywhere)
  std::vector<std::string> exclude;  // none may match
  bool ignore_case = false;          // the patterns match regardless of case
  // An input without the field: "drop" or "keep"; "" = keep for a rule of `exclude` only
  // (nothing to exclude), drop otherwise (nothing shows it passes).
  std::string missing;
};

// What `measure` can name, in the order the docs list them.
inline constexpr const char* kFilterMeasures[] = {"input_faces", "faces", "vertices", "components", "closed_components",
                                                  "boundary_loops", "non_manifold_edges", "non_manifold_vertices", "file_bytes"};

nlohmann::json filter_rules_json(const std::vector<FilterRule>& rules);
// Throws MeshError naming the rule (1-based) for an unknown key or a wrong type.
std::vector<FilterRule> parse_filter_rules(const nlohmann::json& j);
// Throws MeshError naming the rule for an impossible one (no condition, both field and measure,
// a pattern PCRE2 does not compile, a pattern on a measure).
void check_filter_rules(const std::vector<FilterRule>& rules);

// The rules on fields, compiled once (PCRE2, UTF, match limits bounded); refusal() is thread-safe.
class FieldFilter {
 public:
  explicit FieldFilter(const std::vector<FilterRule>& rules);
  ~FieldFilter();
  FieldFilter(const FieldFilter&) = delete;
  FieldFilter& operator=(const FieldFilter&) = delete;
  bool empty() const { return rules_.empty(); }
  // Why the first failing rule drops the input ("filter 2 (license in [...]): license = \"by-nc\""), or "".
  // Cost: the metadata parsed once, each pattern matched once per value.
  std::string refusal(const InputItem& item) const;

 private:
  struct Compiled;
  std::vector<Compiled> rules_;
};

// Why the first failing measure rule drops an input whose measures are `measured` (an object
// of kFilterMeasures names to numbers), or "".
std::string measure_refusal(const std::vector<FilterRule>& rules, const nlohmann::json& measured);

}  // namespace edgebench
