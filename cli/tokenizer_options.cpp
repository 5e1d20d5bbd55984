#include "tokenizer_options.h"

namespace edgebench::cli {

void add_tokenizers_option(CLI::App* cmd, std::vector<TokenizerKind>& kinds) {
  kinds = all_tokenizers();
  cmd->add_option_function<std::vector<std::string>>(
         "--tokenizers,--tokenizer",
         [&kinds](const std::vector<std::string>& names) {
           kinds.clear();
           for (const auto& name : names) {
             auto k = parse_tokenizer_name(name);
             if (!k) throw CLI::ValidationError("--tokenizers", unknown_tokenizer_message(name));
             kinds.push_back(*k);
           }
         },
         "comma-separated, from: " + tokenizer_names() + " (default: all)")
      ->delimiter(',');
}

std::string tokenizer_option_help(const std::string& default_name) {
  return tokenizer_names(", ") + " (default " + default_name + ")";
}

}  // namespace edgebench::cli
