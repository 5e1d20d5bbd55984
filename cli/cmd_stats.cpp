// edgebench stats --tokenizers LIST --input DIR_OR_FILES... --json OUT.json
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "tokenizer_options.h"
#include "edgebench/metrics/input_quality.h"
#include "edgebench/metrics/tokenizer_stats.h"

namespace edgebench::cli {

void add_stats(CLI::App& app) {
  struct Args {
    std::vector<TokenizerKind> kinds;
    std::vector<std::string> inputs;
    std::string json;
    size_t min_faces = 1, max_faces = 4000;
    bool follow_symlinks = false;
    int bins = token::kDefaultBins, threads = 0;
    double bound = 0.95, timing = 0.25;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("stats", "Tokenizer statistics (paper Table 1) over meshes");
  add_tokenizers_option(cmd, args->kinds);
  cmd->add_option("--input", args->inputs, "mesh files and folders (searched recursively)")->required();
  cmd->add_option("--json", args->json, "write the statistics as JSON");
  cmd->add_flag("--follow-symlinks", args->follow_symlinks, "read symlinks in an input folder that lead out of it (refused by default)");
  cmd->add_option("--min-faces", args->min_faces, "skip meshes with fewer faces after cleaning")->capture_default_str();
  cmd->add_option("--max-faces", args->max_faces, "skip meshes with more faces after cleaning")->capture_default_str();
  cmd->add_option("--bins", args->bins, "quantization bins")->capture_default_str()->check(CLI::Range(2, token::kMaxBins));
  cmd->add_option("--bound", args->bound, "normalization bound")->capture_default_str();
  cmd->add_option("--threads", args->threads, "threads for loading (encoding is timed on one thread; 0 = all)");
  cmd->add_option("--timing-seconds", args->timing, "minimum time per tokenizer's timed passes")->capture_default_str();
  cmd->callback([args] {
    const std::vector<TokenizerKind>& kinds = args->kinds;
    std::vector<SkippedInput> refused;
    const auto files = collect_mesh_files(args->inputs, &refused, args->follow_symlinks);
    std::fprintf(stderr, "edgebench stats: loading %zu files...\n", files.size());
    CorpusOptions options{{args->bound, args->bins}, args->min_faces, args->max_faces, args->threads, &isolated_loader()};
    Corpus corpus = load_corpus(files, options);
    corpus.skipped.insert(corpus.skipped.end(), refused.begin(), refused.end());  // after the loaded inputs' skips

    std::vector<TokenizerStats> stats;
    for (TokenizerKind k : kinds) {
      std::fprintf(stderr, "edgebench stats: %s on %zu meshes...\n", std::string(tokenizer_name(k)).c_str(),
                   corpus.meshes.size());
      stats.push_back(measure_tokenizer(k, corpus, {args->timing}));
    }
    std::map<std::string, size_t> reasons;
    for (const auto& s : corpus.skipped) {
      std::string r = s.reason.substr(0, s.reason.find(" ("));
      ++reasons[r.substr(0, r.find(':'))];
    }
    std::printf("inputs: %zu files, %zu meshes tokenized, %zu skipped\n", files.size() + refused.size(), corpus.meshes.size(),
                corpus.skipped.size());
    for (const auto& [reason, count] : reasons) std::printf("  skipped %4zu: %s\n", count, reason.c_str());
    const InputQuality quality = input_quality(corpus);
    std::printf("%s", format_input_quality(quality).c_str());
    std::printf("%s", format_stats_table(stats).c_str());
    std::printf("ratio = mean of per-mesh tokens/(9F); ratio_tot = all tokens/(9 * all F); speed = encode alone, 1 thread\n");

    if (args->json.empty()) return;
    nlohmann::json j;
    j["inputs"] = files.size() + refused.size();
    j["meshes"] = corpus.meshes.size();
    j["preparation"] = {{"bound", args->bound}, {"bins", args->bins}, {"min_faces", args->min_faces},
                        {"max_faces", args->max_faces}};
    j["skipped"] = nlohmann::json::array();
    for (const auto& s : corpus.skipped) j["skipped"].push_back({{"path", s.path}, {"reason", s.reason}});
    j["skipped_by_reason"] = reasons;
    j["input_quality"] = input_quality_json(quality);
    for (const auto& s : stats) j["tokenizers"][std::string(tokenizer_name(s.kind))] = tokenizer_stats_json(s);
    std::ofstream out(args->json);
    out << j.dump(2) << "\n";
    if (!out.flush()) throw std::runtime_error(args->json + ": write failed");
  });
}

}  // namespace edgebench::cli
