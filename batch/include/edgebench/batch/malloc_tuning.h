// For processes that handle mesh after mesh (the CLI, the loader helper): glibc's malloc keeps
// freed memory for the next mesh instead of returning large blocks to the kernel after every
// one. assimp's OBJ importer allocates 16 MB per file; returned each time, the next file pays
// the page faults again (5% of prep's time on the corpus).
#pragma once
#include <malloc.h>

namespace edgebench {

inline void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum on 64-bit
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

}  // namespace edgebench
