#include "edgebench/prep/config.h"

#include <nlohmann/json.hpp>
#include <sstream>
#include <toml++/toml.h>

#include "edgebench/core/json_number.h"
#include "edgebench/core/orient.h"
#include "edgebench/core/text_file.h"
#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench {
namespace {

nlohmann::json to_json(const PrepConfig& c) {
  return {{"bound", c.prepare.bound},
          {"bins", c.prepare.bins},
          {"min_faces", c.min_faces},
          {"max_faces", c.max_faces},
          {"tokenizer", c.tokenizer},
          {"points", c.points},
          {"augment", c.augment},
          {"scale_bound_min", c.scale_bound_min},
          {"scale_bound_max", c.scale_bound_max},
          {"rotation_step_degrees", c.rotation_step_degrees},
          {"decimate_probability", c.decimate_probability},
          {"decimate_min_faces", c.decimate_min_faces},
          {"orient", c.orient},
          {"self_intersection_budget", c.self_intersection_budget},
          {"max_self_intersections", c.max_self_intersections},
          {"dedupe", c.dedupe},
          {"near_duplicates", c.near_duplicates},
          {"near_duplicate_bins", c.near_duplicate_bins},
          {"dedupe_against", c.dedupe_against},
          {"write_mesh", c.write_mesh},
          {"shard_max_samples", c.shard_max_samples},
          {"shard_max_bytes", c.shard_max_bytes},
          {"max_file_bytes", c.max_file_bytes},
          {"max_input_faces", c.max_input_faces},
          {"follow_symlinks", c.follow_symlinks},
          {"filters", filter_rules_json(c.filters)},
          {"seed", c.seed}};
}

template <typename T>
void take(const nlohmann::json& j, const char* key, T& field) {
  if (!j.contains(key)) return;
  if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string> || std::is_same_v<T, std::vector<std::string>>)
    field = j.at(key).get<T>();
  else field = json_number<T>(j.at(key), std::string("config key '") + key + "'");
}

}  // namespace

void apply_prep_config_json(PrepConfig& c, const std::string& text, const std::string& source, std::set<std::string>* given) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object()) throw MeshError(source + ": a config must be a JSON object");
    const nlohmann::json known = to_json(c);
    for (const auto& [key, value] : j.items())
      if (!known.contains(key)) throw MeshError(source + ": unknown config key '" + key + "'");
    if (given)
      for (const auto& [key, value] : j.items()) given->insert(key);
    take(j, "bound", c.prepare.bound);
    take(j, "bins", c.prepare.bins);
    take(j, "min_faces", c.min_faces);
    take(j, "max_faces", c.max_faces);
    take(j, "tokenizer", c.tokenizer);
    take(j, "points", c.points);
    take(j, "augment", c.augment);
    take(j, "scale_bound_min", c.scale_bound_min);
    take(j, "scale_bound_max", c.scale_bound_max);
    take(j, "rotation_step_degrees", c.rotation_step_degrees);
    take(j, "decimate_probability", c.decimate_probability);
    take(j, "decimate_min_faces", c.decimate_min_faces);
    take(j, "orient", c.orient);
    take(j, "self_intersection_budget", c.self_intersection_budget);
    take(j, "max_self_intersections", c.max_self_intersections);
    take(j, "dedupe", c.dedupe);
    take(j, "near_duplicates", c.near_duplicates);
    take(j, "near_duplicate_bins", c.near_duplicate_bins);
    take(j, "dedupe_against", c.dedupe_against);
    take(j, "write_mesh", c.write_mesh);
    take(j, "shard_max_samples", c.shard_max_samples);
    take(j, "shard_max_bytes", c.shard_max_bytes);
    take(j, "max_file_bytes", c.max_file_bytes);
    take(j, "max_input_faces", c.max_input_faces);
    take(j, "follow_symlinks", c.follow_symlinks);
    if (j.contains("filters")) c.filters = parse_filter_rules(j["filters"]);
    take(j, "seed", c.seed);
  } catch (const nlohmann::json::exception& e) {
    throw MeshError(source + ": " + e.what());
  } catch (const MeshError& e) {
    throw MeshError(source + ": " + e.what());
  }
}

std::string prep_config_toml_as_json(const std::string& text, const std::string& source) {
  try {
    std::ostringstream json;
    json << toml::json_formatter{toml::parse(text, source)};
    return json.str();
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    throw MeshError(source + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) + ": " + std::string(e.description()));
  }
}

PrepConfig load_prep_config(const std::string& path, std::set<std::string>* given) {
  PrepConfig c;
  const std::string text = read_whole_file(path);
  apply_prep_config_json(c, lower_extension(path) == ".toml" ? prep_config_toml_as_json(text, path) : text, path, given);
  return c;
}

std::string prep_config_json(const PrepConfig& c) { return to_json(c).dump(2); }

void check_prep_config(const PrepConfig& c) {
  auto fail = [](const std::string& why) { throw MeshError("invalid config: " + why); };
  if (!parse_tokenizer_name(c.tokenizer)) fail(unknown_tokenizer_message(c.tokenizer));
  if (c.prepare.bins < 2 || c.prepare.bins > token::kMaxBins)
    fail("bins must lie in 2.." + std::to_string(token::kMaxBins) + " (token ids are stored as int16)");
  if (!(c.prepare.bound > 0 && c.prepare.bound <= 1)) fail("bound must lie in (0, 1]");
  if (!(c.scale_bound_min > 0 && c.scale_bound_min <= c.scale_bound_max && c.scale_bound_max <= 1))
    fail("need 0 < scale_bound_min <= scale_bound_max <= 1");
  if (c.min_faces > c.max_faces) fail("min_faces > max_faces");
  if (!parse_orient_mode(c.orient)) fail("orient must be one of " + std::string(kOrientModes) + ", not '" + c.orient + "'");
  if (c.augment < 0) fail("augment must be >= 0");
  if (c.rotation_step_degrees <= 0 || c.rotation_step_degrees > 360) fail("rotation_step_degrees must lie in 1..360");
  if (c.shard_max_samples == 0 || c.shard_max_bytes == 0) fail("shard limits must be positive");
  if (!(c.near_duplicate_bins >= 0 && c.near_duplicate_bins <= 64)) fail("near_duplicate_bins must lie in [0, 64]");
  try {
    check_filter_rules(c.filters);
  } catch (const MeshError& e) {
    fail(e.what());
  }
}

}  // namespace edgebench
