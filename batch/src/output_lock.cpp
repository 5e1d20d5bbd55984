#include "edgebench/batch/output_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "edgebench/core/mesh.h"

namespace edgebench {
namespace {

std::string holder_text(int fd) {
  char buf[512];
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  std::string s(buf, n > 0 ? size_t(n) : 0);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s.empty() ? "another edgebench process (it has not written its name yet)" : s;
}

std::string my_description(const std::string& command) {
  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);
  char when[64] = "";
  const std::time_t now = std::time(nullptr);
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return "edgebench " + command + ", pid " + std::to_string(getpid()) + ", host " + host + ", since " + when + "\n";
}

}  // namespace

OutputLock::OutputLock(const std::string& folder, const std::string& command)
    : path_((std::filesystem::path(folder) / kFileName).string()) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw MeshError(folder + ": cannot create the output folder: " + ec.message());
  // A holder that releases removes the file; one that opened the old file before the removal
  // then holds a lock on a name nobody sees. So after locking, check that the name still leads
  // to the locked file, else start again.
  for (;;) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw MeshError(folder + ": cannot create " + kFileName + ": " + std::strerror(errno));
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      const std::string holder = holder_text(fd_);
      ::close(fd_);
      if (err == EWOULDBLOCK)
        throw MeshError(folder + ": in use by " + holder + "; wait for that run to end (or stop it), or use another folder");
      throw MeshError(folder + ": cannot lock " + kFileName + ": " + std::strerror(err));
    }
    struct stat held {}, named {};
    if (fstat(fd_, &held) == 0 && stat(path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev)
      break;
    ::close(fd_);
  }
  const std::string me = my_description(command);
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, me.data(), me.size(), 0) != ssize_t(me.size())) {
    // The lock holds without the name; a refused writer then says "another edgebench process".
  }
}

void OutputLock::moved_to(const std::string& folder) { path_ = (std::filesystem::path(folder) / kFileName).string(); }

OutputLock::~OutputLock() {
  ::unlink(path_.c_str());  // while still holding it: nobody can be refused by a released lock
  ::close(fd_);
}

std::string output_lock_holder(const std::string& folder) {
  const std::string path = (std::filesystem::path(folder) / OutputLock::kFileName).string();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return {};
  std::string holder;
  if (flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK) holder = holder_text(fd);
  ::close(fd);
  return holder;
}

}  // namespace edgebench
