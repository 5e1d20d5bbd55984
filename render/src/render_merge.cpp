// `edgebench render --merge`: the parts of a split render as one run's output.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "edgebench/batch/output_lock.h"
#include "edgebench/batch/path_text.h"
#include "edgebench/core/text_file.h"
#include "edgebench/render/batch.h"
#include "render_output.h"

namespace edgebench::render {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& why) { throw std::runtime_error(why); }

json read_part_index(const fs::path& part, size_t index, size_t count) {
  if (!output_lock_holder(part.string()).empty()) fail(part.string() + ": still being written (" + output_lock_holder(part.string()) + ")");
  if (!fs::is_regular_file(part / "index.json")) fail(part.string() + ": not a finished render (no index.json)");
  const json j = json::parse(read_whole_file((part / "index.json").string()), nullptr, false);
  if (!j.is_object() || !j.contains("options") || !j.contains("objects") || !j["objects"].is_array())
    fail(part.string() + "/index.json: not a render index");
  if (!j.contains("part") || j["part"].value("index", size_t(-1)) != index || j["part"].value("count", size_t(0)) != count)
    fail(part.string() + ": is " + (j.contains("part") ? "part " + j["part"].value("index", json()).dump() + " of " +
                                                             j["part"].value("count", json()).dump()
                                                       : "not a part of a split render") +
         "; give all " + std::to_string(count) + " parts, in order");
  return j;
}

// The object's files (its folder, or its tar) from `part` under `out`: hard links where the
// filesystem allows, else copies.
void place_object(const fs::path& part, const fs::path& out, const json& entry) {
  const std::string name = entry.contains("tar") ? entry["tar"].get<std::string>() : entry.at("folder").get<std::string>();
  const fs::path from = part / name, to = out / name;
  const auto link = [](const fs::path& a, const fs::path& b) {
    fs::create_directories(b.parent_path());
    std::error_code ec;
    fs::create_hard_link(a, b, ec);
    if (ec) copy_file_exactly(a.string(), b.string());
  };
  if (fs::is_regular_file(from)) return link(from, to);
  if (!fs::is_directory(from)) fail(from.string() + ": listed in index.json but missing");
  for (const auto& e : fs::recursive_directory_iterator(from))
    if (e.is_regular_file()) link(e.path(), to / e.path().lexically_relative(from));
}

}  // namespace

RenderBatchSummary merge_render_outputs(const std::vector<std::string>& parts, const std::string& out_dir) {
  if (parts.empty()) fail("render --merge: no part folders given");
  fs::path out = fs::path(out_dir).lexically_normal();
  if (!out.has_filename()) out = out.parent_path();
  std::error_code ec;
  if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec)))
    fail(out.string() + ": exists and is not an empty folder; render --merge writes a new folder");
  std::vector<json> indexes;
  for (size_t i = 0; i < parts.size(); ++i) indexes.push_back(read_part_index(parts[i], i, parts.size()));
  size_t expected_begin = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (indexes[i]["options"] != indexes[0]["options"]) fail(parts[i] + ": rendered with other options than " + parts[0]);
    if (indexes[i]["part"].value("begin", size_t(-1)) != expected_begin || indexes[i]["part"]["inputs_total"] != indexes[0]["part"]["inputs_total"])
      fail(parts[i] + ": its inputs do not follow the previous part's (parts of another run?)");
    expected_begin = indexes[i]["part"].value("end", size_t(0));
  }
  if (expected_begin != indexes[0]["part"].value("inputs_total", size_t(0))) fail(parts.back() + ": the parts do not cover every input");

  const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  std::string hidden = ".";  // built in steps: GCC 12 warns (-Wrestrict) on "." + string
  hidden += out.filename().string();
  hidden += ".merge-" + std::to_string(::getpid()) + ".tmp";
  const fs::path staging = parent / hidden;
  fs::remove_all(staging);
  RenderBatchSummary summary;
  try {
    OutputLock lock(staging.string(), "render --merge");
    write_render_marker(staging);
    json objects = json::array();
    std::vector<std::pair<size_t, std::string>> failures;  // input -> line
    std::set<std::string> taken;
    for (size_t i = 0; i < parts.size(); ++i) {
      for (const json& entry : indexes[i]["objects"]) {
        if (!taken.insert(entry.at("folder").get<std::string>()).second) {  // as one run: the second is refused
          json line = {{"input", entry.at("input")}, {"stage", "input"},
                       {"reason", "duplicate uid '" + printable_name(name_field(entry, "uid")) + "' (its folder is taken)"}};
          for (const char* k : {"uid", "uid_hex", "path", "path_hex"})
            if (entry.contains(k)) line[k] = entry[k];
          failures.emplace_back(entry["input"].get<size_t>(), line.dump() + "\n");
          ++summary.failures;
          continue;
        }
        place_object(parts[i], staging, entry);
        summary.views += entry.contains("views") ? entry["views"].size() : 0;
        objects.push_back(entry);
      }
      std::istringstream lines(read_whole_file((fs::path(parts[i]) / "failures.jsonl").string()));
      for (std::string line; std::getline(lines, line);) {
        const json j = json::parse(line, nullptr, false);
        if (!j.is_object() || !j.contains("input")) fail(parts[i] + "/failures.jsonl: a line without its input index (an older render?)");
        failures.emplace_back(j["input"].get<size_t>(), line + "\n");
        ++summary.failures;
      }
    }
    std::stable_sort(failures.begin(), failures.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string failure_text;
    for (const auto& f : failures) failure_text += f.second;
    write_file_atomically((staging / "failures.jsonl").string(), failure_text);
    write_file_atomically((staging / "index.json").string(), json{{"options", indexes[0]["options"]}, {"objects", objects}}.dump(2) + "\n");
    fs::rename(staging, out, ec);  // onto a missing or empty folder only
    if (ec) fail(out.string() + ": cannot put the merged output in place (" + ec.message() + "); nothing was changed");
    lock.moved_to(out.string());
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  summary.inputs = indexes[0]["part"].value("inputs_total", size_t(0));
  summary.objects = summary.inputs - summary.failures;
  return summary;
}

}  // namespace edgebench::render
