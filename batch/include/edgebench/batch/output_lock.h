// One writer per output folder. prep (fresh or --resume), merge and render hold an exclusive
// flock(2) on FOLDER/.edgebench.lock for their whole run; the file says who holds it (command,
// pid, host, start time) so a refused second writer can name the holder. The kernel drops the
// lock when the holder exits, also on kill -9, so a stale file never blocks: only a live
// holder does. The file is removed when the lock is released normally, so finished outputs
// hold only what the run wrote. Cost: about six system calls to take (open, flock, two stats,
// truncate, write), two to release.
#pragma once
#include <string>

namespace edgebench {

class OutputLock {
 public:
  // Takes the lock, creating `folder` if needed. Throws MeshError naming the folder and the
  // holder when another process holds it, or when the folder cannot be created or locked.
  OutputLock(const std::string& folder, const std::string& command);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  // The locked folder was renamed to `folder` (merge's staging folder put in place): release
  // then removes the file under its new name.
  void moved_to(const std::string& folder);

  static constexpr const char* kFileName = ".edgebench.lock";

 private:
  std::string path_;
  int fd_ = -1;
};

// Who holds the lock of `folder` ("edgebench prep, pid 12, host h, since ..."), or an empty
// string when nobody does (no file, or a stale one).
std::string output_lock_holder(const std::string& folder);

}  // namespace edgebench
