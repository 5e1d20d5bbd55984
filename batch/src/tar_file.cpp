#include "edgebench/batch/tar_file.h"

#include <archive.h>
#include <archive_entry.h>
#include <xxhash.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <memory>
#include <vector>
#include <cstring>
#include <filesystem>

#include "edgebench/batch/path_text.h"
#include "edgebench/core/mesh.h"

namespace edgebench {
namespace {
std::string error_of(archive* a) {
  const char* e = archive_error_string(a);
  std::string out = e ? e : "unknown error";
  if (archive_errno(a) > 0) out += std::string(" (") + std::strerror(archive_errno(a)) + ")";  // e.g. No space left on device
  return out;
}
}  // namespace

// The archive writes through our callbacks, so the shard's XXH3 is computed from the blocks as
// they go out (no second read of a shard that may be hundreds of MB, in the serial stage).
struct ShardWriter::Archive {
  archive* a = nullptr;
  int fd = -1;
  XXH3_state_t* hash = XXH3_createState();
  ~Archive() {
    if (a) archive_write_free(a);
    if (fd >= 0) ::close(fd);
    XXH3_freeState(hash);
  }
  static la_ssize_t write_block(archive* a, void* self, const void* data, size_t size) {
    auto* w = static_cast<Archive*>(self);
    for (size_t done = 0; done < size;) {
      const ssize_t n = ::write(w->fd, static_cast<const char*>(data) + done, size - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        archive_set_error(a, n < 0 ? errno : EIO, "write failed");
        return -1;
      }
      done += size_t(n);
    }
    XXH3_64bits_update(w->hash, data, size);
    return la_ssize_t(size);
  }
  static int close_file(archive* a, void* self) {
    auto* w = static_cast<Archive*>(self);
    const int fd = w->fd;
    w->fd = -1;
    if (fd >= 0 && ::close(fd) != 0) {
      archive_set_error(a, errno, "close failed");
      return ARCHIVE_FATAL;
    }
    return ARCHIVE_OK;
  }
};

ShardWriter::ShardWriter(std::string final_path)
    : final_path_(std::move(final_path)), tmp_path_(final_path_ + ".tmp"), archive_(std::make_unique<Archive>()) {
  archive_->a = archive_write_new();
  archive_write_set_format_ustar(archive_->a);
  // 1 MB writes instead of libarchive's 10 KB: a system call costs microseconds in a VM, and
  // the writer is the pipeline's serial stage. No padding after the last member, so the bytes
  // do not depend on the block size.
  archive_write_set_bytes_per_block(archive_->a, 1 << 20);
  archive_write_set_bytes_in_last_block(archive_->a, 1);
  XXH3_64bits_reset(archive_->hash);
  archive_->fd = ::open(tmp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (archive_->fd < 0) throw MeshError(tmp_path_ + ": cannot create shard: " + std::strerror(errno));
  if (archive_write_open(archive_->a, archive_.get(), nullptr, &Archive::write_block, &Archive::close_file) != ARCHIVE_OK)
    throw MeshError(tmp_path_ + ": cannot create shard: " + error_of(archive_->a));
}

ShardWriter::~ShardWriter() {
  if (!archive_) return;
  archive_.reset();
  std::error_code ec;
  std::filesystem::remove(tmp_path_, ec);
}

void ShardWriter::add(const std::string& name, const std::string& bytes) {
  archive_entry* e = archive_entry_new();
  archive_entry_set_pathname(e, name.c_str());
  archive_entry_set_size(e, la_int64_t(bytes.size()));
  archive_entry_set_filetype(e, AE_IFREG);
  archive_entry_set_perm(e, 0644);
  archive_entry_set_mtime(e, 0, 0);
  archive_entry_set_uid(e, 0);
  archive_entry_set_gid(e, 0);
  const bool ok = archive_write_header(archive_->a, e) == ARCHIVE_OK &&
                  archive_write_data(archive_->a, bytes.data(), bytes.size()) == la_ssize_t(bytes.size());
  archive_entry_free(e);
  if (!ok) throw MeshError(tmp_path_ + ": cannot write " + name + ": " + error_of(archive_->a));
  bytes_ += bytes.size();
}

void ShardWriter::finish() {
  const bool ok = archive_write_close(archive_->a) == ARCHIVE_OK;
  const std::string error = ok ? "" : error_of(archive_->a);
  xxh3_ = hex64(XXH3_64bits_digest(archive_->hash));
  archive_.reset();
  if (!ok) {
    std::remove(tmp_path_.c_str());
    throw MeshError(tmp_path_ + ": cannot finish shard: " + error);
  }
  std::error_code ec;
  std::filesystem::rename(tmp_path_, final_path_, ec);
  if (ec) throw MeshError(final_path_ + ": cannot rename the finished shard: " + ec.message());
}

std::string file_xxh3(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw MeshError(path + ": cannot open: " + std::strerror(errno));
  std::unique_ptr<XXH3_state_t, XXH_errorcode (*)(XXH3_state_t*)> state(XXH3_createState(), &XXH3_freeState);
  XXH3_64bits_reset(state.get());
  std::vector<char> block(1 << 20);
  for (size_t n; (n = std::fread(block.data(), 1, block.size(), f.get())) > 0;) XXH3_64bits_update(state.get(), block.data(), n);
  if (std::ferror(f.get())) throw MeshError(path + ": read error");
  return hex64(XXH3_64bits_digest(state.get()));
}

std::vector<ShardMember> read_shard(const std::string& path, uint64_t max_member_bytes) {
  archive* a = archive_read_new();
  archive_read_support_format_tar(a);
  std::vector<ShardMember> members;
  auto fail = [&](const std::string& why) {
    const std::string message = path + ": " + why + (archive_error_string(a) ? ": " + error_of(a) : "");
    archive_read_free(a);
    return MeshError(message);
  };
  if (archive_read_open_filename(a, path.c_str(), 1 << 16) != ARCHIVE_OK) throw fail("cannot open shard");
  archive_entry* e;
  for (int r; (r = archive_read_next_header(a, &e)) != ARCHIVE_EOF;) {
    if (r != ARCHIVE_OK) throw fail("corrupt shard");
    if (archive_entry_filetype(e) != AE_IFREG) continue;
    const la_int64_t size = archive_entry_size(e);
    if (size < 0 || uint64_t(size) > max_member_bytes) throw fail("member too large");
    ShardMember m{archive_entry_pathname(e) ? archive_entry_pathname(e) : "", std::string(size_t(size), '\0')};
    if (archive_read_data(a, m.data.data(), m.data.size()) != size) throw fail("truncated member " + m.name);
    members.push_back(std::move(m));
  }
  archive_read_free(a);
  return members;
}

}  // namespace edgebench
