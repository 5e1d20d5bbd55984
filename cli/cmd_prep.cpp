// edgebench prep --input DIR|MANIFEST|ARCHIVE --out OUT [--metadata TABLE] [--config FILE] [--threads N] [--seed S]
//                [--shard-index I --num-shards N] [--augment K] [--tokenizer NAME] [--resume] [--quiet]
// edgebench merge OUT1 OUT2 ... --out OUT
// edgebench verify OUT
#include <cstdio>

#include "commands.h"
#include "tokenizer_options.h"
#include "edgebench/prep/pipeline.h"

namespace edgebench::cli {
namespace {

void print_summary(const char* what, const PrepSummary& s, const std::string& out) {
  std::printf("%s: %zu inputs -> %zu samples in %zu shards, %zu failure-log lines (%s/failures.jsonl)", what, s.inputs,
              s.samples, s.shards, s.failures, out.c_str());
  if (s.resumed_inputs) std::printf(", %zu inputs done by the earlier run", s.resumed_inputs);
  if (s.seconds > 0) std::printf(", %.1f s", s.seconds);
  std::printf("\n");
  print_failure_reasons(s.failure_reasons);
  std::fflush(stdout);
}

}  // namespace

void add_prep(CLI::App& app) {
  struct Args {
    PrepOptions options;
    std::string config;
    std::optional<uint64_t> seed;
    std::optional<size_t> part_index, part_count, max_faces, points;
    std::optional<int> augment;
    std::optional<std::string> tokenizer;
    bool in_process = false, follow_symlinks = false;
    std::optional<double> max_failure_rate;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("prep", "Prepare training shards (WebDataset tar) from raw meshes");
  cmd->add_option("--input", a->options.input,
                  "folder (searched recursively; an objaverse download's layout is recognised), archive (tar, tar.gz, zip), "
                  "or manifest (text: PATH[<TAB>UID]; .jsonl; .csv with a header, TRELLIS's metadata.csv among them)")->required();
  cmd->add_option("--metadata", a->options.metadata_tables,
                  "a table joined into the inputs' metadata by uid (.csv with a uid column, Cap3D's uid,caption CSV, or .jsonl); repeatable");
  cmd->add_option("--out", a->options.out, "output folder")->required();
  cmd->add_option("--config", a->config, "config file, TOML (.toml) or JSON; see docs/PREP.md for every key and its default");
  cmd->add_option("--threads", a->options.threads, "worker threads (0 = all cores); outputs do not depend on it");
  cmd->add_option("--seed", a->seed, "global seed for augmentation and point sampling (default 0)");
  cmd->add_option("--shard-index", a->part_index, "this part of a split run (also SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX)");
  cmd->add_option("--num-shards", a->part_count, "number of parts (also SLURM_ARRAY_TASK_COUNT, EDGEBENCH_NUM_PARTS)");
  cmd->add_option("--augment", a->augment, "augmented variants per mesh besides the original (default 0)");
  cmd->add_option("--tokenizer", a->tokenizer, tokenizer_option_help("edgerunner; overrides the config's tokenizer"));
  cmd->add_option("--max-faces", a->max_faces, "skip meshes with more faces after cleaning (default 4000)");
  cmd->add_option("--points", a->points, "surface samples per sample (default 8192)");
  cmd->add_flag("--resume", a->options.resume, "continue a killed run: keep finished shards, redo the rest");
  cmd->add_flag("--follow-symlinks", a->follow_symlinks, "read symlinks in the input folder that lead out of it (refused by default)");
  cmd->add_flag("--force", a->options.force, "a fresh run into a non-empty folder: remove the prep-named files in it (listed) and keep the rest");
  add_max_failure_rate_option(cmd, a->max_failure_rate);
  cmd->add_option("--load-timeout", a->options.isolation.time_budget_s, "seconds one input may take (loading and processing, in its helper process) before it is skipped (default 60)");
  cmd->add_option("--load-memory-mb", a->options.isolation.memory_limit_mb, "address-space limit of each helper process (default 8192)");
  cmd->add_flag("--no-isolation", a->in_process, "load and process inputs in this process, not in helpers (for debugging; a crashing importer then ends the run)");
  cmd->add_flag("--quiet", a->options.quiet, "no progress output");
  cmd->callback([a] {
    PrepOptions o = a->options;
    std::set<std::string>& given = o.config_given;
    if (!a->config.empty()) o.config = load_prep_config(a->config, &given);
    if (a->seed) o.config.seed = *a->seed, given.insert("seed");
    if (a->augment) o.config.augment = *a->augment, given.insert("augment");
    if (a->tokenizer) o.config.tokenizer = *a->tokenizer, given.insert("tokenizer");
    if (a->max_faces) o.config.max_faces = *a->max_faces, given.insert("max_faces");
    if (a->points) o.config.points = *a->points, given.insert("points");
    if (a->follow_symlinks) o.config.follow_symlinks = true, given.insert("follow_symlinks");
    try {
      o.part = resolve_part(a->part_index, a->part_count);
    } catch (const MeshError& e) {  // a usage error: exit 2
      throw CLI::ValidationError(e.what());
    }
    if (!a->in_process) o.isolation.worker_command = load_worker_command();
    const PrepSummary summary = run_prep(o);
    print_summary("prep", summary, o.out);
    exit_on_failure_rate(summary.failed_inputs, summary.inputs, a->max_failure_rate);
  });
}

void add_merge(CLI::App& app) {
  struct Args {
    std::vector<std::string> parts;
    std::string out;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("merge", "Merge the outputs of part runs (--shard-index/--num-shards) into one");
  cmd->add_option("parts", a->parts, "part output folders, in part order")->required();
  cmd->add_option("--out", a->out, "merged output folder")->required();
  cmd->callback([a] { print_summary("merge", merge_prep_outputs(a->parts, a->out), a->out); });
}

void add_verify(CLI::App& app) {
  auto out = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("verify", "Check a prep or merge output: index vs files vs failure log, every sample, checksums (exit 1 on any problem)");
  cmd->add_option("out", *out, "prep or merge output folder")->required();
  cmd->callback([out] {
    const std::vector<std::string> problems = verify_prep_output(*out);
    for (const std::string& p : problems) std::printf("%s: %s\n", out->c_str(), p.c_str());
    if (!problems.empty()) {
      std::fprintf(stderr, "edgebench verify: %zu problems in %s\n", problems.size(), out->c_str());
      throw Exit{1};
    }
    std::printf("%s: ok\n", out->c_str());
  });
}

}  // namespace edgebench::cli
