// How a batch command (prep, render) splits its inputs (inputs.h) into parts for cluster job
// arrays: one contiguous block per part, merged back in part order.
#pragma once
#include <cstddef>
#include <optional>
#include <utility>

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

}  // namespace edgebench
