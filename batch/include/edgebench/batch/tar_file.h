// Tar files written reproducibly and read back: prep's WebDataset shards (members sharing a key
// per sample, SPEC 8) and render's one tar per object (--tar).
// Written under a temporary name and renamed when complete, so a final name always holds a
// whole shard. Entries are byte-reproducible: mode 0644, owner 0, mtime 0.
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace edgebench {

class ShardWriter {
 public:
  explicit ShardWriter(std::string final_path);  // opens final_path + ".tmp"; throws MeshError
  ~ShardWriter();                                // an unfinished shard's temporary file is removed
  ShardWriter(const ShardWriter&) = delete;
  ShardWriter& operator=(const ShardWriter&) = delete;

  void add(const std::string& name, const std::string& bytes);  // throws MeshError (disk full, ...)
  void finish();                                                // close, then rename to the final name
  uint64_t bytes() const { return bytes_; }                     // payload written so far
  const std::string& xxh3() const { return xxh3_; }             // after finish(): file_xxh3 of the shard

 private:
  struct Archive;
  std::string final_path_, tmp_path_, xxh3_;
  std::unique_ptr<Archive> archive_;
  uint64_t bytes_ = 0;
};

struct ShardMember {
  std::string name;
  std::string data;
};

// Reads every regular member of a tar file. Throws MeshError naming the file on a corrupt one.
// Members larger than `max_member_bytes` are refused.
std::vector<ShardMember> read_shard(const std::string& path, uint64_t max_member_bytes = 1ull << 32);

// XXH3-64 of a whole file as 16 hex digits: the checksum index.json records per shard (it
// detects accidental damage, not tampering). Reads the file once in 1 MB blocks. Throws
// MeshError naming the file when it cannot be read.
std::string file_xxh3(const std::string& path);

}  // namespace edgebench
