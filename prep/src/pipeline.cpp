// The prep run: resume bookkeeping, the TBB pipeline, and the ordered writer.
#include "edgebench/prep/pipeline.h"

#include <tbb/info.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <unordered_map>

#include "edgebench/batch/output_lock.h"
#include "edgebench/batch/path_text.h"
#include "edgebench/batch/progress.h"
#include "edgebench/prep/filters.h"
#include "edgebench/core/version.h"
#include "edgebench/batch/tar_file.h"
#include "duplicates.h"
#include "journal.h"
#include "output_folder.h"
#include "prep_internal.h"

namespace edgebench {
namespace fs = std::filesystem;
using namespace prep;

namespace prep {

std::string shard_name(size_t n) {
  char b[32];
  std::snprintf(b, sizeof b, "shard-%06zu.tar", n);
  return b;
}

}  // namespace prep

namespace {

// Appends and flushes, so a killed run loses at most the line being written.
class AppendFile {
 public:
  AppendFile(const fs::path& p, uint64_t keep_bytes) : path_(p.string()) {
    if (fs::exists(p)) fs::resize_file(p, keep_bytes);
    f_ = std::fopen(path_.c_str(), "ab");
    if (!f_) throw MeshError(path_ + ": cannot open for writing");
    bytes_ = keep_bytes;
  }
  ~AppendFile() { std::fclose(f_); }
  void write(const std::string& s) {
    if (std::fwrite(s.data(), 1, s.size(), f_) != s.size() || std::fflush(f_) != 0)
      throw MeshError(path_ + ": write failed (disk full?)");
    bytes_ += s.size();
  }
  uint64_t bytes() const { return bytes_; }

 private:
  std::string path_;
  FILE* f_;
  uint64_t bytes_ = 0;
};

// What an earlier run of the same configuration left behind, checked against the files.
struct ResumeState {
  size_t next_input = 0, shards = 0, failures = 0;
  uint64_t failure_bytes = 0, journal_bytes = 0;
  bool finished = false;
  std::vector<JournalEntry> entries;
};

// What a killed run may have left: prep's own temporaries, the shard after the last kept one
// (renamed, not yet journalled), and journalled shards after a damaged one. A shard name the
// journal does not explain is someone else's: refuse, never overwrite it.
void remove_leftovers(const fs::path& out, size_t kept_shards, const std::set<std::string>& journalled) {
  std::vector<std::string> stray;
  for (const auto& f : fs::directory_iterator(out)) {
    const std::string name = f.path().filename().string();
    if (!is_prep_file_name(name)) continue;
    if (is_temporary_name(name)) {
      fs::remove(f.path());
    } else if (name.rfind("shard-", 0) == 0 && name >= shard_name(kept_shards)) {
      if (name == shard_name(kept_shards) || journalled.count(name)) fs::remove(f.path());
      else stray.push_back(name);
    }
  }
  if (stray.empty()) return;
  std::sort(stray.begin(), stray.end());
  throw MeshError(out.string() + ": holds " + stray.front() +
                  (stray.size() > 1 ? " (and " + std::to_string(stray.size() - 1) + " more)" : "") +
                  ", which this run's journal does not list; move it away to resume");
}

ResumeState recover(const fs::path& out, size_t begin) {
  ResumeState s;
  s.next_input = begin;
  const std::vector<JournalEntry> journal = read_journal((out / "journal.jsonl").string());
  std::set<std::string> journalled;  // every shard the journal says this run wrote
  for (const JournalEntry& e : journal) journalled.insert(e.shard);
  for (const JournalEntry& e : journal) {
    std::error_code ec;
    if (!e.shard.empty() && fs::file_size(out / e.shard, ec) != e.bytes) break;  // missing or changed: redo from here
    s.next_input = e.next_input;
    s.failure_bytes = e.failure_bytes;
    s.failures = e.failures;
    s.shards += e.shard.empty() ? 0 : 1;
    s.finished = e.final;
    s.journal_bytes += e.line_bytes;  // as written, maybe by an older version: not re-serialized
    s.entries.push_back(e);
  }
  remove_leftovers(out, s.shards, journalled);
  return s;
}

class OrderedWriter {
 public:
  // `split`: one part of several. Near duplicates are then left to the merge (the parts' kept
  // meshes are recorded with their geometry), which decides them in input order over all parts
  // as one run would: "near" is not transitive, so a part alone cannot know which of its meshes
  // the run keeps.
  // `kept`: the dedupe_against outputs' samples.
  OrderedWriter(const fs::path& out, const PrepConfig& config, const ResumeState& s, DuplicateIndex kept, bool split)
      : out_(out), config_(config), failures_(out / "failures.jsonl", s.failure_bytes),
        journal_(out / "journal.jsonl", s.journal_bytes), entries_(s.entries), shards_(s.shards),
        failure_lines_(s.failures), next_input_(s.next_input), kept_(std::move(kept)), split_(split) {
    add_kept_samples(kept_, entries_);
  }

  void consume(const ProcessedInput& p) {
    const std::string hash = hex64(p.content_hash);
    if (p.accepted && config_.dedupe) {
      // The line carries the kept mesh's hash: a merge names the run's first copy by it.
      if (const auto m = kept_.find(hash, p.shape, split_ ? std::string() : p.geometry)) {
        log(duplicate_failure(p.index, p.item.uid, p.item.source_path(), *m), p.item);
        return advance(p.index);
      }
    }
    for (const auto& f : p.failures) log(f, p.item);
    bool original_written = false;
    for (const auto& s : p.samples) {
      if (!shard_) shard_ = std::make_unique<ShardWriter>((out_ / shard_name(shards_)).string());
      for (const auto& [name, bytes] : s.members) shard_->add(name, bytes);
      records_.push_back({s.key, p.item.uid, p.item.source_path(), p.index, s.variant, hash, s.faces,
                          s.variant == 0 ? p.shape : std::vector<double>(), s.variant == 0 ? p.geometry : std::string(),
                          p.item.metadata});
      original_written |= s.variant == 0;
    }
    // Only a mesh that is in a shard can be what later copies are duplicates of.
    if (p.accepted && config_.dedupe && original_written) kept_.add(hash, p.shape, p.item.uid, p.geometry);
    advance(p.index);
    if (shard_ && (records_.size() >= config_.shard_max_samples || shard_->bytes() >= config_.shard_max_bytes))
      close_shard(false);
  }

  void finish() { close_shard(true); }

  size_t samples() const {
    size_t n = records_.size();
    for (const auto& e : entries_) n += e.samples;
    return n;
  }
  size_t failures() const { return failure_lines_; }
  size_t shards() const { return shards_; }
  const std::vector<JournalEntry>& entries() const { return entries_; }

 private:
  void log(Failure f, const InputItem& item) {
    f.metadata = item.metadata;
    failures_.write(failure_json_line(f));
    ++failure_lines_;
  }
  void advance(size_t index) { next_input_ = index + 1; }

  void close_shard(bool final) {
    JournalEntry e;
    if (shard_) {
      shard_->finish();
      e.xxh3 = shard_->xxh3();
      shard_.reset();
      e.shard = shard_name(shards_++);
      e.bytes = fs::file_size(out_ / e.shard);
    }
    if (e.shard.empty() && !final) return;
    e.samples = records_.size();
    e.next_input = next_input_;
    e.failure_bytes = failures_.bytes();
    e.failures = failure_lines_;
    e.final = final;
    e.records = std::move(records_);
    records_.clear();
    journal_.write(journal_line(e));
    entries_.push_back(std::move(e));
  }

  fs::path out_;
  const PrepConfig& config_;
  AppendFile failures_, journal_;
  std::vector<JournalEntry> entries_;
  size_t shards_, failure_lines_, next_input_;
  std::unique_ptr<ShardWriter> shard_;
  std::vector<SampleRecord> records_;
  DuplicateIndex kept_;  // meshes in shards (and dedupe_against's), what later copies are duplicates of
  bool split_;
};

std::string run_description(const PrepOptions& o, size_t begin, size_t end, size_t total) {
  nlohmann::json j = nlohmann::json::parse(prep_config_json(o.config));
  nlohmann::json run = {{"input", o.input},
                        {"inputs_total", total},
                        {"part", {{"index", o.part.index}, {"count", o.part.count}, {"begin", begin}, {"end", end}}},
                        {"config", j}};
  if (!o.metadata_tables.empty()) run["metadata_tables"] = o.metadata_tables;  // absent before 0.9: resumable
  return run.dump(2);
}

// The input a run.json records ("" when it records none as text).
std::string recorded_input(const std::string& description) {
  const nlohmann::json j = nlohmann::json::parse(description, nullptr, false);
  return j.is_object() && j.contains("input") && j["input"].is_string() ? j["input"].get<std::string>() : "";
}

struct Claim {
  std::string description;  // run.json of the run that owns OUT from now on
  PrepConfig config;        // what this run does
};

// Config keys the folder's run.json lacks (an earlier version wrote it) take the behaviour of
// that version (`filled`), unless the user gave another value: then resuming would mix two
// behaviours in one training set, and it is refused. Returns what it took ("key = value, ...").
std::string take_earlier_behaviour(const PrepOptions& o, const nlohmann::json& folder, const nlohmann::json& filled,
                                   nlohmann::json& now) {
  std::string taken;
  for (const auto& [key, value] : filled.at("config").items()) {
    nlohmann::json& mine = now["config"][key];
    if (folder.at("config").contains(key) || mine == value) continue;
    if (o.config_given.count(key))
      throw MeshError(o.out + ": was started by an earlier version, which ran without config key '" + key + "' (as " + key +
                      " = " + value.dump() + "); it cannot resume with " + key + " = " + mine.dump() +
                      ": leave the key out to go on as it began, or start a new folder");
    mine = value;
    taken += (taken.empty() ? "" : ", ") + key + " = " + value.dump();
  }
  return taken;
}

// Who owns OUT from now on (held under its lock): an earlier run, if `--resume` continues one
// with the same input, part and config; otherwise `description`, written into an empty folder
// (or one `--force` may clear).
Claim claim_output(const PrepOptions& o, const std::string& description) {
  const fs::path out(o.out), config_file = out / "run.json";
  if (!fs::exists(config_file) && !fs::exists(out / "journal.jsonl")) {
    claim_fresh_folder(out, o.force);
    write_file_atomically(config_file.string(), description);
    return {description, o.config};
  }
  if (!o.resume) throw MeshError(o.out + ": holds an earlier prep run (use --resume, or another folder)");
  const std::string before = read_whole_file(config_file.string());
  const nlohmann::json folder = nlohmann::json::parse(before, nullptr, false), filled = with_every_config_key(folder);
  nlohmann::json now = nlohmann::json::parse(description);
  Claim claim{before, o.config};  // "in" and "in/" are one input: keep the folder's own words
  std::string taken;
  if (filled.is_object() && filled.contains("config") && filled["config"].is_object()) {
    taken = take_earlier_behaviour(o, folder, filled, now);
    if (!taken.empty()) apply_prep_config_json(claim.config, now["config"].dump(), out.string() + "/run.json");
  }
  if (const std::string why = run_difference(filled.is_discarded() ? before : filled.dump(2), now.dump(2)); !why.empty())
    throw MeshError(o.out + ": was made from another input, part or config; cannot resume it with these (" + why + ")");
  if (!taken.empty())  // also with --quiet: it says what the rest of the run does
    std::fprintf(stderr, "prep: --resume: %s was started by an earlier version; it goes on as it began: %s\n", o.out.c_str(),
                 taken.c_str());
  return claim;
}

}  // namespace

namespace prep {
void write_prep_index(const fs::path& out, const std::string& description, const std::vector<JournalEntry>& entries,
                      size_t inputs, const StatusLayout& status) {
  nlohmann::json index = nlohmann::json::parse(description);
  index["version"] = std::string("edgebench ") + kVersion;
  index["format"] = "webdataset: KEY.tokens.npy (int16 model ids, no BOS/EOS), KEY.points.npy (float32 N x 6), "
                    "KEY.json, KEY.mesh.ply (quantized mesh, uint16 bins)";
  index["inputs"] = inputs;
  index["shards"] = nlohmann::json::array();
  size_t samples = 0, failures = 0;
  std::string sample_lines;
  for (const auto& e : entries) {
    if (!e.shard.empty())
      index["shards"].push_back(shard_listing(e));
    samples += e.samples;
    failures = e.failures;
    for (const auto& r : e.records) sample_lines += sample_record_line(r, e.shard);
  }
  index["samples"] = samples;
  index["failures"] = failures;
  index["status_table"] = status_layout_json(status);
  const nlohmann::json& part = index.at("part");
  write_file_atomically((out / status.file_name()).string(),
                        status_table(status, entries, out / "failures.jsonl", part.at("begin"), part.at("end")));
  write_file_atomically((out / "samples.jsonl").string(), sample_lines);
  write_file_atomically((out / "index.json").string(), index.dump(2) + "\n");
}
}  // namespace prep

PrepSummary run_prep(const PrepOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  check_prep_config(o.config);
  const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
  const MeshLoader loader(o.isolation);
  loader.start_helpers(size_t(threads));  // they start while the inputs are listed
  tbb::task_arena arena(threads);
  const ListOptions listing{o.config.follow_symlinks, o.metadata_tables, o.config.max_file_bytes, o.quiet};
  InputList list = arena.execute([&] { return list_input_table(o.input, listing); });
  const auto range = part_range(list.items.size(), o.part);
  const size_t begin = range.first, end = range.second;  // plain names: lambdas below capture them
  const fs::path out(o.out);
  // The dedupe_against outputs' samples. Read before the folder is touched (a folder that
  // cannot be used stops the run), again if a resumed earlier-version run dedupes otherwise.
  auto kept_before = [](const PrepConfig& c) {
    DuplicateIndex kept(c.near_duplicates, c.near_duplicate_bins);
    if (c.dedupe) add_dedupe_against(kept, c.dedupe_against, c.prepare.bins, c.prepare.bound);
    return kept;
  };
  DuplicateIndex kept = kept_before(o.config);
  const OutputLock lock(o.out, o.resume ? "prep --resume" : "prep");
  const Claim claim = claim_output(o, run_description(o, begin, end, list.items.size()));
  const std::string& description = claim.description;
  // A resumed run goes on with the input as the folder spells it ("in", "in/", "in/./" and a
  // relative or absolute path are one input): the paths its samples record stay those of the
  // run it continues.
  if (const std::string spelled = recorded_input(description); !spelled.empty() && spelled != o.input)
    list = arena.execute([&] { return list_input_table(spelled, listing); });
  const std::vector<InputItem>& inputs = list.items;
  const StatusLayout status{list.csv, list.columns};
  const ResumeState state = recover(out, begin);
  if (claim.config.near_duplicates != o.config.near_duplicates || claim.config.near_duplicate_bins != o.config.near_duplicate_bins)
    kept = kept_before(claim.config);

  PrepSummary summary;
  summary.inputs = end - begin;
  summary.resumed_inputs = state.next_input - begin;
  OrderedWriter writer(out, claim.config, state, std::move(kept), o.part.count > 1);
  Progress progress("prep", "meshes", end - begin, state.next_input - begin, o.quiet);
  if (!state.finished) {
    size_t next = state.next_input;
    const PrepConfig& config = claim.config;
    const std::string config_json = prep_config_json(config);
    const FieldFilter field_filter(config.filters);
    auto process = [&](size_t i) {
      if (!inputs[i].refusal.empty()) return failed_input(i, inputs[i], "load", inputs[i].refusal);
      if (std::string why = field_filter.refusal(inputs[i]); !why.empty()) return failed_input(i, inputs[i], "filter", why);
      return loader.isolated() ? process_input_in_helper(i, inputs[i], config_json, loader)
                               : process_input(i, inputs[i], config, loader);
    };
    // A write error (disk full) stops the reader and lets the items in flight drain, instead of
    // cancelling the pipeline (which would abandon them); it is rethrown after the pipeline.
    std::exception_ptr write_error;
    std::atomic<bool> failed{false};
    arena.execute([&] {
      using Item = std::shared_ptr<ProcessedInput>;
      // 32 inputs in flight per thread: the writer takes inputs in order, so one slow input
      // (a large file) stalls the others once the window is full; 4 per thread cost 20% of the
      // 2-thread speed on the corpus. Memory stays bounded (an item is one processed mesh).
      tbb::parallel_pipeline(
          size_t(32 * arena.max_concurrency()),
          tbb::make_filter<void, size_t>(tbb::filter_mode::serial_in_order,
                                         [&](tbb::flow_control& fc) -> size_t {
                                           if (next >= end || failed.load(std::memory_order_acquire)) fc.stop();
                                           return next++;
                                         }) &
              tbb::make_filter<size_t, Item>(tbb::filter_mode::parallel,
                                             [&](size_t i) { return std::make_shared<ProcessedInput>(process(i)); }) &
              tbb::make_filter<Item, void>(tbb::filter_mode::serial_in_order, [&](const Item& p) {
                if (failed.load(std::memory_order_relaxed)) return;
                try {
                  writer.consume(*p);
                } catch (...) {
                  write_error = std::current_exception();
                  failed.store(true, std::memory_order_release);
                  return;
                }
                progress.update(p->index + 1 - begin, writer.failures());
              }));
    });
    if (write_error) std::rethrow_exception(write_error);
    writer.finish();
  }
  progress.finish(end - begin, writer.failures());
  write_prep_index(out, description, writer.entries(), end - begin, status);
  summary.samples = writer.samples();
  summary.failures = writer.failures();
  summary.shards = writer.shards();
  const FailureCounts counts = count_failures(out, writer.entries(), end - begin);
  summary.failed_inputs = counts.failed_inputs;
  summary.failure_reasons = counts.reasons;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace edgebench
