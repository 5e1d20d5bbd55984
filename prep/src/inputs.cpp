#include "edgebench/prep/inputs.h"

#include <cctype>
#include <cstdio>

namespace edgebench {

std::string sample_key(size_t input_index, const std::string& uid, int variant) {
  char prefix[32];
  std::snprintf(prefix, sizeof prefix, "%08zu_", input_index);
  // The end of the uid names the file best; 60 characters keep every member name within the
  // 100 bytes of a plain ustar header.
  std::string key = prefix;
  for (char c : uid.substr(uid.size() > 60 ? uid.size() - 60 : 0))
    key += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return key + "_v" + std::to_string(variant);
}

}  // namespace edgebench
