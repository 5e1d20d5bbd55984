// Loading in helper processes: a crash, a hang or a runaway allocation inside an importer
// (third-party code: assimp) costs one input, not the run.
//
// Each helper is a long-lived process running `worker_command` (the CLI's
// `edgebench-load-worker`), connected by a Unix socket pair; requests are paths (or tasks,
// run_task), replies are meshes (or the task's reply). Cost per load: one round trip plus two
// copies of the mesh, no process start (0.19 ms per file more than in process on the corpus,
// bench/bench_loader.cpp).
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "edgebench/load/load.h"

namespace edgebench {

struct IsolationOptions {
  std::vector<std::string> worker_command;  // argv of the helper; empty: load in this process
  double time_budget_s = 60;                // per load; a helper over it is killed
  size_t memory_limit_mb = 8192;            // address-space limit of each helper (RLIMIT_AS)
};

class MeshLoader {
 public:
  explicit MeshLoader(IsolationOptions options = {});
  ~MeshLoader();
  MeshLoader(const MeshLoader&) = delete;
  MeshLoader& operator=(const MeshLoader&) = delete;

  // load_mesh, in a helper when isolation is on. Thread-safe: concurrent calls use separate
  // helpers (started on demand, restarted after a crash or a timeout). Throws MeshError naming
  // the file for what load_mesh throws, and for "the loader helper crashed (signal N, ...)",
  // "exceeded the time budget" or "ran out of memory". Throws std::runtime_error when no
  // helper can start or a helper exits by itself (a broken installation, never an input's doing).
  Mesh load(const std::string& path, const LoadOptions& options = {}) const;

  // Like load(), but the helper runs its HelperTask on `task` (bytes the caller encodes) and
  // returns the task's reply: prep does all of an input's work in the helper, so its own
  // thread only waits and the helper never waits for it. Same guards and errors as load();
  // `path` names the input in them. Only when isolated().
  std::string run_task(const std::string& path, const std::string& task) const;

  // Starts up to `count` helpers now instead of at the first loads, so their start-up (exec,
  // dynamic linking: ~15 ms each) overlaps the caller's own (listing the inputs). Throws
  // std::runtime_error when a helper cannot start. No-op when not isolated.
  void start_helpers(size_t count) const;

  bool isolated() const;

 private:
  std::string exchange(const std::string& path, const std::string& request, const char* activity) const;
  struct Pool;
  std::unique_ptr<Pool> pool_;
};

// What a helper does for MeshLoader::run_task: request bytes in, reply bytes out; a MeshError
// it throws goes back to the caller.
using HelperTask = std::function<std::string(const std::string& task)>;

// The helper's side: reads requests from `in_fd`, writes replies to `out_fd`, until end of
// input. Sets the address-space limit first. Returns the process exit code.
int run_load_worker(int in_fd, int out_fd, size_t memory_limit_mb, const HelperTask& task = {});

}  // namespace edgebench
