// The tokenizer table is the one list of tokenizers: every row is reachable by its name, and
// every help text, error and doc that lists tokenizers names all of them.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "cli_runner.h"
#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench {
namespace {

std::string read_source(const std::string& relative) {
  std::ifstream in(std::string(EDGEBENCH_SOURCE_DIR) + "/" + relative);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(TokenizerTable, EveryKindHasOneRowAndItsNameParses) {
  for (int k = 0; k <= int(TokenizerKind::EdgeRunnerOpt); ++k) {
    const auto kind = TokenizerKind(k);
    EXPECT_EQ(tokenizer_info(kind).kind, kind) << k;
    EXPECT_EQ(parse_tokenizer_name(tokenizer_name(kind)), kind) << k;
  }
  EXPECT_EQ(tokenizer_table().size(), all_tokenizers().size());
  EXPECT_EQ(tokenizer_bins(TokenizerKind::Amt, 512), kAmtBins);
  EXPECT_EQ(tokenizer_bins(TokenizerKind::Meto, 256), 256);
}

TEST(TokenizerTable, EveryHelpTextAndErrorNamesEveryTokenizer) {
  const std::vector<std::string> commands = {"tokenize --help", "detokenize --help", "prep --help", "stats --help",
                                             "report table1 --help", "tokenize --tokenizer bogus x.obj --out x.json"};
  for (const std::string& c : commands) {
    const testing::CliRun r = testing::run_cli(c);
    for (const TokenizerInfo& t : tokenizer_table())
      EXPECT_NE(r.output.find(std::string(t.name)), std::string::npos) << "edgebench " << c << " lacks " << t.name;
  }
  EXPECT_NE(unknown_tokenizer_message("bogus").find(tokenizer_names()), std::string::npos);
}

// docs/TOKENIZERS.md holds the table row for row; README and PREP.md name every tokenizer.
TEST(TokenizerTable, DocsHoldEveryRow) {
  const std::string table = read_source("docs/TOKENIZERS.md");
  for (const TokenizerInfo& t : tokenizer_table()) {
    std::string row = "| `";  // appended, not "| `" + ...: GCC 12's -Wrestrict misreads that insert
    row += std::string(t.name) + "` | " + std::string(t.summary) + " | " +
                            (t.fixed_bins ? std::to_string(t.fixed_bins) : std::string("the quantization's")) +
                            " | " + (t.keeps_orientation ? "yes" : "no") + " | " + std::string(t.encoder) + " | " +
                            std::string(t.decoder) + " | " + std::string(t.raw_ids) + " |";
    EXPECT_NE(table.find(row), std::string::npos) << "docs/TOKENIZERS.md lacks the row\n" << row;
    std::string quoted = "`";
    quoted += std::string(t.name) + "`";
    for (const char* doc : {"README.md", "docs/PREP.md", "docs/ARCHITECTURE.md"})
      EXPECT_NE(read_source(doc).find(quoted), std::string::npos) << doc << " lacks " << t.name;
  }
}

}  // namespace
}  // namespace edgebench
