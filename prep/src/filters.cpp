#define PCRE2_CODE_UNIT_WIDTH 8
#include "edgebench/prep/filters.h"

#include <pcre2.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>

#include "edgebench/batch/path_text.h"
#include "edgebench/core/mesh.h"

namespace edgebench {
namespace {

// A pattern that backtracks without end (nested quantifiers on a long caption) stops here: the
// input is dropped with a reason saying so, the same way on every run.
constexpr uint32_t kMatchLimit = 10'000'000;

std::string rule_name(size_t i) { return "filter " + std::to_string(i + 1); }

// The rule as people read it: "license in [by, cc0]", "faces <= 800", "caption excludes /scene/".
std::string describe(const FilterRule& r) {
  const std::string& name = r.field.empty() ? r.measure : r.field;
  std::string d;
  auto add = [&](const std::string& part) { d += (d.empty() ? "" : ", ") + part; };
  auto number = [](double v) {  // 4000, not 4000.0
    return v == std::floor(v) && std::fabs(v) < 1e15 ? std::to_string(int64_t(v)) : nlohmann::json(v).dump();
  };
  auto list = [](const std::vector<std::string>& xs, const char* open, const char* close) {
    std::string s;
    for (const auto& x : xs) s += (s.empty() ? "" : ", ") + (open + x + close);
    return s;
  };
  if (!r.in.empty()) add(name + " in [" + list(r.in, "", "") + "]");
  if (r.min) add(name + " >= " + number(*r.min));
  if (r.max) add(name + " <= " + number(*r.max));
  const char* flags = r.ignore_case ? "/i" : "/";
  if (!r.include.empty()) add(name + " matches " + list(r.include, "/", flags));
  if (!r.exclude.empty()) add(name + " excludes " + list(r.exclude, "/", flags));
  return d;
}

bool drops_when_missing(const FilterRule& r) {
  if (!r.missing.empty()) return r.missing == "drop";
  return !(r.in.empty() && !r.min && !r.max && r.include.empty());
}

// The values a rule looks at: a list's elements, or the value itself; null is no value.
std::vector<nlohmann::json> values_of(const nlohmann::json& v) {
  if (v.is_null()) return {};
  if (v.is_array()) return {v.begin(), v.end()};
  return {v};
}

std::string text_of(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::optional<double> number_of(const nlohmann::json& v) {
  if (v.is_number()) return v.get<double>();
  if (!v.is_string()) return std::nullopt;
  const std::string s = v.get<std::string>();
  char* end = nullptr;
  const double d = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(d)) return std::nullopt;
  return d;
}

std::string shown(const nlohmann::json& v) {
  std::string s = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return s.size() > 80 ? s.substr(0, 77) + "..." : s;
}

}  // namespace

nlohmann::json filter_rules_json(const std::vector<FilterRule>& rules) {
  nlohmann::json out = nlohmann::json::array();
  for (const FilterRule& r : rules) {
    nlohmann::json j = nlohmann::json::object();
    if (!r.field.empty()) j["field"] = r.field;
    if (!r.measure.empty()) j["measure"] = r.measure;
    if (!r.in.empty()) j["in"] = r.in;
    if (r.min) j["min"] = *r.min;
    if (r.max) j["max"] = *r.max;
    if (!r.include.empty()) j["include"] = r.include;
    if (!r.exclude.empty()) j["exclude"] = r.exclude;
    if (r.ignore_case) j["ignore_case"] = true;
    if (!r.missing.empty()) j["missing"] = r.missing;
    out.push_back(j);
  }
  return out;
}

std::vector<FilterRule> parse_filter_rules(const nlohmann::json& j) {
  if (!j.is_array()) throw MeshError("config key 'filters' must be a list of rules ([[filters]] in TOML)");
  std::vector<FilterRule> rules;
  for (size_t i = 0; i < j.size(); ++i) {
    const nlohmann::json& r = j[i];
    const std::string where = "config key 'filters', " + rule_name(i) + ": ";
    if (!r.is_object()) throw MeshError(where + "a rule is a table/object");
    FilterRule rule;
    try {
      for (const auto& [key, value] : r.items()) {
        if (key == "field") rule.field = value.get<std::string>();
        else if (key == "measure") rule.measure = value.get<std::string>();
        else if (key == "in") for (const auto& x : value) rule.in.push_back(text_of(x));
        else if (key == "min") rule.min = value.get<double>();
        else if (key == "max") rule.max = value.get<double>();
        else if (key == "include") rule.include = value.get<std::vector<std::string>>();
        else if (key == "exclude") rule.exclude = value.get<std::vector<std::string>>();
        else if (key == "ignore_case") rule.ignore_case = value.get<bool>();
        else if (key == "missing") rule.missing = value.get<std::string>();
        else throw MeshError(where + "unknown key '" + key + "' (field, measure, in, min, max, include, exclude, ignore_case, missing)");
      }
    } catch (const nlohmann::json::exception& e) {
      throw MeshError(where + e.what());
    }
    rules.push_back(std::move(rule));
  }
  return rules;
}

struct FieldFilter::Compiled {
  const FilterRule* rule = nullptr;
  size_t index = 0;
  std::vector<pcre2_code*> include, exclude;  // freed by ~FieldFilter
};

namespace {

pcre2_code* compile(const std::string& pattern, bool ignore_case, const std::string& where) {
  int error = 0;
  PCRE2_SIZE offset = 0;
  const uint32_t options = PCRE2_UTF | PCRE2_MATCH_INVALID_UTF | (ignore_case ? PCRE2_CASELESS : 0);
  pcre2_code* code = pcre2_compile(reinterpret_cast<PCRE2_SPTR>(pattern.data()), pattern.size(), options, &error, &offset, nullptr);
  if (!code) {
    PCRE2_UCHAR message[256];
    pcre2_get_error_message(error, message, sizeof message);
    throw MeshError(where + "pattern /" + pattern + "/ does not compile at offset " + std::to_string(offset) + ": " +
                    reinterpret_cast<const char*>(message));
  }
  return code;
}

// 1 match, 0 none, -1 the match limit was reached.
int matches(pcre2_code* code, const std::string& text) {
  pcre2_match_data* data = pcre2_match_data_create_from_pattern(code, nullptr);
  pcre2_match_context* context = pcre2_match_context_create(nullptr);
  pcre2_set_match_limit(context, kMatchLimit);
  const int r = pcre2_match(code, reinterpret_cast<PCRE2_SPTR>(text.data()), text.size(), 0, 0, data, context);
  pcre2_match_context_free(context);
  pcre2_match_data_free(data);
  return r >= 0 ? 1 : r == PCRE2_ERROR_NOMATCH ? 0 : -1;
}

}  // namespace

void check_filter_rules(const std::vector<FilterRule>& rules) {
  for (size_t i = 0; i < rules.size(); ++i) {
    const FilterRule& r = rules[i];
    const std::string where = "filters: " + rule_name(i) + ": ";
    if (r.field.empty() == r.measure.empty()) throw MeshError(where + "give exactly one of `field` and `measure`");
    if (!r.measure.empty() && std::find_if(std::begin(kFilterMeasures), std::end(kFilterMeasures),
                                           [&](const char* m) { return r.measure == m; }) == std::end(kFilterMeasures)) {
      std::string known;
      for (const char* m : kFilterMeasures) known += (known.empty() ? "" : ", ") + std::string(m);
      throw MeshError(where + "unknown measure '" + r.measure + "' (" + known + ")");
    }
    if (r.in.empty() && !r.min && !r.max && r.include.empty() && r.exclude.empty())
      throw MeshError(where + "no condition (in, min, max, include, exclude)");
    if (!r.measure.empty() && (!r.include.empty() || !r.exclude.empty()))
      throw MeshError(where + "a measure is a number: use in, min, max");
    if (r.min && r.max && *r.min > *r.max) throw MeshError(where + "min > max");
    if (!r.missing.empty() && r.missing != "drop" && r.missing != "keep") throw MeshError(where + "missing is \"drop\" or \"keep\"");
    for (const auto* patterns : {&r.include, &r.exclude})
      for (const std::string& p : *patterns) pcre2_code_free(compile(p, r.ignore_case, where));
  }
}

FieldFilter::FieldFilter(const std::vector<FilterRule>& rules) {
  check_filter_rules(rules);  // every pattern compiles: nothing below throws
  for (size_t i = 0; i < rules.size(); ++i) {
    if (rules[i].field.empty()) continue;
    Compiled c;
    c.rule = &rules[i], c.index = i;
    rules_.push_back(c);
    for (const std::string& p : rules[i].include) rules_.back().include.push_back(compile(p, rules[i].ignore_case, rule_name(i) + ": "));
    for (const std::string& p : rules[i].exclude) rules_.back().exclude.push_back(compile(p, rules[i].ignore_case, rule_name(i) + ": "));
  }
}

FieldFilter::~FieldFilter() {
  for (Compiled& c : rules_) {
    for (pcre2_code* p : c.include) pcre2_code_free(p);
    for (pcre2_code* p : c.exclude) pcre2_code_free(p);
  }
}

namespace {

// Why `value` (null: missing) fails rule `r`, or "".
std::string rule_refusal(const FilterRule& r, size_t index, const nlohmann::json& value,
                         const std::vector<pcre2_code*>& include, const std::vector<pcre2_code*>& exclude) {
  const std::string& name = r.field.empty() ? r.measure : r.field;
  const std::string head = rule_name(index) + " (" + describe(r) + "): ";
  const std::vector<nlohmann::json> values = values_of(value);
  if (values.empty()) return drops_when_missing(r) ? head + "no " + name : "";
  auto any = [&](auto&& pass) { return std::any_of(values.begin(), values.end(), pass); };
  bool over_limit = false;
  auto match_any = [&](const std::vector<pcre2_code*>& codes, const nlohmann::json& v) {
    for (pcre2_code* code : codes) {
      const int m = matches(code, text_of(v));
      over_limit |= m < 0;
      if (m > 0) return true;
    }
    return false;
  };
  const bool passes =
      (r.in.empty() || any([&](const nlohmann::json& v) { return std::find(r.in.begin(), r.in.end(), text_of(v)) != r.in.end(); })) &&
      (!r.min || any([&](const nlohmann::json& v) { const auto d = number_of(v); return d && *d >= *r.min; })) &&
      (!r.max || any([&](const nlohmann::json& v) { const auto d = number_of(v); return d && *d <= *r.max; })) &&
      (include.empty() || any([&](const nlohmann::json& v) { return match_any(include, v); })) &&
      !(!exclude.empty() && any([&](const nlohmann::json& v) { return match_any(exclude, v); }));
  if (over_limit) return head + "a pattern ran over PCRE2's match limit on " + name + " = " + shown(value);
  return passes ? "" : head + name + " = " + shown(value);
}

}  // namespace

std::string FieldFilter::refusal(const InputItem& item) const {
  if (rules_.empty()) return "";
  const nlohmann::json metadata = item.metadata.empty() ? nlohmann::json::object() : nlohmann::json::parse(item.metadata);
  for (const Compiled& c : rules_) {
    const std::string& f = c.rule->field;
    nlohmann::json value;
    if (f == "uid") value = item.uid;
    else if (f == "path") value = item.source_path();
    else if (f == "file_name") value = std::filesystem::path(item.source_path()).filename().string();
    else if (metadata.contains(f)) value = metadata[f];
    if (value.is_string() && !is_valid_utf8(value.get<std::string>())) value = printable_name(value.get<std::string>());
    if (std::string why = rule_refusal(*c.rule, c.index, value, c.include, c.exclude); !why.empty()) return why;
  }
  return "";
}

std::string measure_refusal(const std::vector<FilterRule>& rules, const nlohmann::json& measured) {
  for (size_t i = 0; i < rules.size(); ++i) {
    if (rules[i].measure.empty()) continue;
    const auto v = measured.find(rules[i].measure);
    if (std::string why = rule_refusal(rules[i], i, v == measured.end() ? nlohmann::json() : *v, {}, {}); !why.empty()) return why;
  }
  return "";
}

}  // namespace edgebench
