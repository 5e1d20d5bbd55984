// How `prep` splits its inputs (edgebench/core/inputs.h) into parts for cluster job arrays.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "edgebench/core/inputs.h"

namespace edgebench {

struct Part {
  size_t index = 0;
  size_t count = 1;
};

// Flags win; otherwise SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT, or Kubernetes'
// JOB_COMPLETION_INDEX with EDGEBENCH_NUM_PARTS; otherwise the whole input.
Part resolve_part(std::optional<size_t> index, std::optional<size_t> count);

// Contiguous block [begin, end) of `n` inputs for `part`: concatenating the parts in order
// gives the full input order, so "first occurrence" means the same in a split run.
std::pair<size_t, size_t> part_range(size_t n, const Part& part);

// A tar-safe sample key: [A-Za-z0-9_-] only (no dots, no slashes), at most 74 characters,
// unique through the input index: NNNNNNNN_<last 60 characters of the uid>_vK.
std::string sample_key(size_t input_index, const std::string& uid, int variant);

}  // namespace edgebench
