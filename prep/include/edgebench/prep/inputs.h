// prep's inputs: the parts of a split run (batch/parts.h) and the sample key of each input.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "edgebench/batch/inputs.h"
#include "edgebench/batch/parts.h"

namespace edgebench {

// A tar-safe sample key: [A-Za-z0-9_-] only (no dots, no slashes), at most 74 characters,
// unique through the input index: NNNNNNNN_<last 60 characters of the uid>_vK.
std::string sample_key(size_t input_index, const std::string& uid, int variant);

}  // namespace edgebench
