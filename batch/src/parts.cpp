#include "edgebench/batch/parts.h"

#include <cstdio>
#include <cstdlib>
#include <string>

#include "edgebench/core/mesh.h"

namespace edgebench {
namespace {

std::optional<size_t> env_number(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return std::nullopt;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v, &end, 10);
  if (*end) throw MeshError(std::string(name) + "=" + v + " is not a number");
  return size_t(n);
}

}  // namespace

Part resolve_part(std::optional<size_t> index, std::optional<size_t> count) {
  // The array size is never read from SLURM_ARRAY_TASK_COUNT: re-submitting one task
  // (sbatch --array=2) makes it 1, and the task would redo the whole input as "part 0 of 1".
  if (index && !count) throw MeshError("--shard-index needs --num-shards (the number of parts of the whole run)");
  if (!index) {
    const char* from = std::getenv("SLURM_ARRAY_TASK_ID") ? "SLURM_ARRAY_TASK_ID" : "JOB_COMPLETION_INDEX";
    index = env_number(from);
    if (!count) count = env_number("EDGEBENCH_NUM_PARTS");
    if (index && !count)
      throw MeshError(std::string(from) + " is set but the number of parts is not: pass --num-shards N (or set EDGEBENCH_NUM_PARTS)");
    if (count && !index)
      throw MeshError("--num-shards (or EDGEBENCH_NUM_PARTS) without a part index: pass --shard-index I");
  }
  Part p;
  p.index = index.value_or(0);
  p.count = count.value_or(1);
  if (p.count == 0 || p.index >= p.count)
    throw MeshError("part " + std::to_string(p.index) + " of " + std::to_string(p.count) + " does not exist (parts are numbered from 0)");
  return p;
}

std::pair<size_t, size_t> part_range(size_t n, const Part& part) {
  return {n * part.index / part.count, n * (part.index + 1) / part.count};
}

}  // namespace edgebench
