// `edgebench verify`: a prep or merge output checked against itself, file by file.
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "edgebench/core/npy.h"
#include "edgebench/batch/output_lock.h"
#include "edgebench/batch/path_text.h"
#include "edgebench/prep/pipeline.h"
#include "edgebench/batch/tar_file.h"
#include "output_folder.h"
#include "prep_internal.h"

namespace edgebench {
namespace fs = std::filesystem;
using namespace prep;

namespace {

using Problems = std::vector<std::string>;

std::string read_whole_file_or_empty(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec) ? read_whole_file(p.string()) : std::string();
}

// Rows of a float32 rows x 6 array (KEY.points.npy), or -1 when the bytes are not one.
long npy_float32_rows(const std::string& b) {
  if (b.size() < 10 || b.compare(0, 6, "\x93NUMPY") != 0) return -1;
  const size_t header = size_t(uint8_t(b[8])) | size_t(uint8_t(b[9])) << 8;
  if (b.size() < 10 + header) return -1;
  const std::string h = b.substr(10, header);
  const size_t shape = h.find("'shape': (");
  if (h.find("'descr': '<f4'") == std::string::npos || shape == std::string::npos) return -1;
  const long rows = std::strtol(h.c_str() + shape + 10, nullptr, 10);
  if (h.find(", 6)", shape) == std::string::npos || rows < 0) return -1;
  return b.size() - 10 - header == size_t(rows) * 6 * 4 ? rows : -1;
}

// The members of one sample against its record; problems are prefixed with the shard name.
void check_sample(const std::string& shard, const SampleRecord& r, const std::map<std::string, std::string>& members,
                  Problems& problems) {
  auto bad = [&](const std::string& what) { problems.push_back(shard + ": " + r.key + ": " + what); };
  for (const auto& [field, bytes] : members)
    if (field != "tokens.npy" && field != "points.npy" && field != "json" && field != "mesh.ply") bad("unexpected member ." + field);
  auto member = [&](const std::string& field) -> const std::string* {
    const auto it = members.find(field);
    if (it == members.end()) bad("no ." + field);
    return it == members.end() ? nullptr : &it->second;
  };
  if (const std::string* t = member("tokens.npy")) {
    try {
      if (parse_npy_integers(*t, r.key).empty()) bad("tokens.npy is empty");
    } catch (const std::exception& e) {
      bad(std::string("tokens.npy: ") + e.what());
    }
  }
  if (const std::string* p = member("points.npy"); p && npy_float32_rows(*p) < 0) bad("points.npy is not a float32 N x 6 array");
  if (const std::string* j = member("json")) {
    try {
      const auto meta = nlohmann::json::parse(*j);
      if (meta.at("key") != r.key) bad("json names key " + meta.at("key").dump());
      if (name_field(meta, "uid") != r.uid) bad("json names another uid than samples.jsonl");
      if (meta.at("variant") != r.variant || meta.at("input_index") != r.input) bad("json: variant or input_index differ from samples.jsonl");
    } catch (const std::exception& e) {
      bad(std::string("json: ") + e.what());
    }
  }
  if (members.count("mesh.ply") && members.at("mesh.ply").compare(0, 4, "ply\n") != 0) bad("mesh.ply is not a PLY file");
}

void check_shard(const fs::path& out, const JournalEntry& e, Problems& problems) {
  const fs::path file = out / e.shard;
  std::error_code ec;
  const uint64_t size = fs::file_size(file, ec);
  if (ec) return problems.push_back(e.shard + ": missing");
  if (size != e.bytes) return problems.push_back(e.shard + ": " + std::to_string(size) + " bytes, index.json says " + std::to_string(e.bytes));
  if (!e.xxh3.empty() && file_xxh3(file.string()) != e.xxh3) return problems.push_back(e.shard + ": checksum differs from index.json (damaged)");
  std::map<std::string, std::map<std::string, std::string>> samples;  // key -> field -> bytes
  try {
    for (ShardMember& m : read_shard(file.string())) {
      const size_t dot = m.name.find('.');
      if (dot == std::string::npos) {
        problems.push_back(e.shard + ": member " + m.name + " has no field suffix");
        continue;
      }
      samples[m.name.substr(0, dot)][m.name.substr(dot + 1)] = std::move(m.data);
    }
  } catch (const std::exception& x) {
    return problems.push_back(x.what());
  }
  std::set<std::string> listed;
  for (const SampleRecord& r : e.records) {
    listed.insert(r.key);
    const auto it = samples.find(r.key);
    if (it == samples.end()) problems.push_back(e.shard + ": " + r.key + ": listed but not in the shard");
    else check_sample(e.shard, r, it->second, problems);
  }
  for (const auto& [key, fields] : samples)
    if (!listed.count(key)) problems.push_back(e.shard + ": " + key + ": in the shard but not in samples.jsonl");
}

nlohmann::json parse_file(const fs::path& p, Problems& problems) {
  try {
    return nlohmann::json::parse(read_whole_file(p.string()));
  } catch (const std::exception& e) {
    problems.push_back(p.filename().string() + ": " + (fs::exists(p) ? std::string("does not parse: ") + e.what() : "missing"));
    return nullptr;
  }
}

// index.json, samples.jsonl and the folder's shard files against the journal.
void check_listing(const fs::path& out, const nlohmann::json& index, const std::vector<JournalEntry>& entries, Problems& problems) {
  std::set<std::string> shards;
  nlohmann::json want = nlohmann::json::array();
  std::string sample_lines;
  size_t samples = 0;
  for (const auto& e : entries) {
    samples += e.samples;
    for (const auto& r : e.records) sample_lines += sample_record_line(r, e.shard);
    if (e.shard.empty()) continue;
    shards.insert(e.shard);
    want.push_back(shard_listing(e));
  }
  if (!index.is_null() &&
      (!index.is_object() || index.value("shards", nlohmann::json()) != want || index.value("samples", -1) != long(samples)))
    problems.push_back("index.json: its shard list or sample count differs from journal.jsonl");
  if (read_whole_file_or_empty(out / "samples.jsonl") != sample_lines) problems.push_back("samples.jsonl: differs from journal.jsonl");
  for (const auto& f : fs::directory_iterator(out)) {
    const std::string name = f.path().filename().string();
    if (name == OutputLock::kFileName) continue;
    if (is_temporary_name(name) && is_prep_file_name(name))
      problems.push_back(name + ": an unfinished write (a run was killed here; --resume finishes it)");
    else if (name.rfind("shard-", 0) == 0 && !shards.count(name))
      problems.push_back(name + ": not listed in index.json (a stray file: readers that glob shard-*.tar would take it)");
  }
}

// Every input of the run's range is a sample or a whole-input failure line, never both.
void check_accounting(const fs::path& out, const nlohmann::json& run, const std::vector<JournalEntry>& entries, Problems& problems) {
  const size_t begin = run.at("part").at("begin"), end = run.at("part").at("end");
  std::map<size_t, int> seen;  // input -> 1 sample, 2 failure, 3 both
  for (const auto& e : entries)
    for (const auto& r : e.records) seen[r.input] |= 1;
  std::istringstream failures(read_whole_file_or_empty(out / "failures.jsonl"));
  size_t lines = 0;
  for (std::string line; std::getline(failures, line); ++lines) {
    try {
      const auto j = nlohmann::json::parse(line);
      const size_t input = j.at("input");
      name_field(j, "path");
      if (input < begin || input >= end) problems.push_back("failures.jsonl:" + std::to_string(lines + 1) + ": input outside this run");
      if (!j.contains("variant")) seen[input] |= 2;
    } catch (const std::exception& e) {
      problems.push_back("failures.jsonl:" + std::to_string(lines + 1) + ": " + e.what());
    }
  }
  if (!entries.empty() && entries.back().failures != lines)
    problems.push_back("failures.jsonl: " + std::to_string(lines) + " lines, the journal says " + std::to_string(entries.back().failures));
  size_t missing = 0, both = 0;
  for (size_t i = begin; i < end; ++i) {
    const auto it = seen.find(i);
    missing += it == seen.end();
    both += it != seen.end() && it->second == 3;
  }
  if (missing) problems.push_back(std::to_string(missing) + " inputs are neither a sample nor a failure-log line");
  if (both) problems.push_back(std::to_string(both) + " inputs are both a sample and a whole-input failure");
}

}  // namespace

std::vector<std::string> verify_prep_output(const std::string& out_dir) {
  if (!fs::is_directory(out_dir)) return {out_dir + ": no such folder"};
  Problems problems;
  if (const std::string holder = output_lock_holder(out_dir); !holder.empty())
    problems.push_back("in use by " + holder + " (it is being written)");
  for (std::string& p : verify_output_files(out_dir)) problems.push_back(std::move(p));
  return problems;
}

namespace prep {

std::vector<std::string> verify_output_files(const fs::path& out) {
  Problems problems;
  const nlohmann::json run = parse_file(out / "run.json", problems);
  const nlohmann::json index = parse_file(out / "index.json", problems);
  uint64_t valid = 0;
  const std::vector<JournalEntry> entries = read_journal((out / "journal.jsonl").string(), &valid);
  std::error_code ec;
  if (fs::file_size(out / "journal.jsonl", ec) != valid || ec) problems.push_back("journal.jsonl: missing, or a line does not parse");
  if (entries.empty() || !entries.back().final) problems.push_back("journal.jsonl: the run did not finish (resume it)");
  if (run.is_null()) return problems;
  check_listing(out, index, entries, problems);
  try {
    check_accounting(out, run, entries, problems);
  } catch (const std::exception& e) {
    problems.push_back(std::string("run.json: ") + e.what());
  }
  if (index.is_object() && index.contains("status_table")) {
    try {
      const StatusLayout layout = status_layout_from_json(index["status_table"]);
      const std::string want = status_table(layout, entries, out / "failures.jsonl", run.at("part").at("begin"), run.at("part").at("end"));
      if (read_whole_file_or_empty(out / layout.file_name()) != want)
        problems.push_back(layout.file_name() + ": differs from the samples and failures it lists (or is missing)");
    } catch (const std::exception& e) {
      problems.push_back(std::string("status table: ") + e.what());
    }
  }
  for (const auto& e : entries)
    if (!e.shard.empty()) check_shard(out, e, problems);
  return problems;
}

}  // namespace prep

}  // namespace edgebench
