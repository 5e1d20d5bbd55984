#include "edgebench/prep/shard.h"

#include <archive.h>
#include <archive_entry.h>
#include <xxhash.h>

#include <cerrno>
#include <cstdio>
#include <memory>
#include <vector>
#include <cstring>
#include <filesystem>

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

struct ShardWriter::Archive {
  archive* a = nullptr;
  ~Archive() {
    if (a) archive_write_free(a);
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
  if (archive_write_open_filename(archive_->a, tmp_path_.c_str()) != ARCHIVE_OK)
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
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(XXH3_64bits_digest(state.get())));
  return hex;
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
