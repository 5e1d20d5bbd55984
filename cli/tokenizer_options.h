// Tokenizer options shared by the commands that take them, all from tokenizer_table().
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench::cli {

// The --tokenizers option of stats and report table1 (--tokenizer is the same option): a
// comma-separated list of tokenizer_table() names, default all of them; parsed into `kinds`.
void add_tokenizers_option(CLI::App* cmd, std::vector<TokenizerKind>& kinds);
// The help text of a single --tokenizer option (tokenize, prep).
std::string tokenizer_option_help(const std::string& default_name);

}  // namespace edgebench::cli
