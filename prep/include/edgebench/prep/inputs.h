// How `prep` splits its inputs (edgebench/batch/inputs.h) into parts for cluster job arrays.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "edgebench/batch/inputs.h"

namespace edgebench {

struct Part {
  size_t index = 0;
  size_t count = 1;
};

// The part index from --shard-index, else SLURM_ARRAY_TASK_ID, else Kubernetes'
// JOB_COMPLETION_INDEX; the count from --num-shards, else EDGEBENCH_NUM_PARTS; neither: the
// whole input. An index without a count (or a count without an index) is an error, so a
// re-submitted task never silently becomes "part 0 of 1". Arrays are numbered from 0.
Part resolve_part(std::optional<size_t> index, std::optional<size_t> count);

// Contiguous block [begin, end) of `n` inputs for `part`: concatenating the parts in order
// gives the full input order, so "first occurrence" means the same in a split run.
std::pair<size_t, size_t> part_range(size_t n, const Part& part);

// A tar-safe sample key: [A-Za-z0-9_-] only (no dots, no slashes), at most 74 characters,
// unique through the input index: NNNNNNNN_<last 60 characters of the uid>_vK.
std::string sample_key(size_t input_index, const std::string& uid, int variant);

}  // namespace edgebench
