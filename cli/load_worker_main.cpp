// edgebench-load-worker --memory-limit-mb N: the loader helper of edgebench::MeshLoader (started
// by prep and render, not by people): loads meshes, and runs prep's per-input processing.
// Requests arrive on stdin and replies leave on stdout, which is why stdout is moved out of the
// way of any library that prints.
#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "edgebench/load/load_isolated.h"
#include "edgebench/batch/malloc_tuning.h"
#include "edgebench/prep/pipeline.h"

int main(int argc, char** argv) {
  edgebench::keep_freed_memory();
  size_t limit = 0;
  if (argc == 3 && std::strcmp(argv[1], "--memory-limit-mb") == 0) limit = std::strtoull(argv[2], nullptr, 10);
  const int in = ::dup(0), out = ::dup(1);
  ::dup2(2, 1);
  const int null = ::open("/dev/null", O_RDONLY);
  if (null >= 0) ::dup2(null, 0);
  return edgebench::run_load_worker(in, out, limit, edgebench::run_prep_input_task);
}
