// The kinds of input list_input_table reads, one source file each.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "edgebench/batch/inputs.h"

namespace edgebench::inputs {

// What the first bytes of a file say it is.
enum class FileKind { kText, kArchive, kCompressed, kBinary };
struct Sniffed {
  FileKind kind = FileKind::kText;
  std::string what;  // "gzip", "zip", "7z", "NUL bytes", ... for messages
};
// Reads at most 64 KB. Throws MeshError when the file cannot be read.
Sniffed sniff_file(const std::string& path);

// The whole decompressed content of a gzip/bzip2/xz/zstd (or plain) file, at most `max_bytes`.
// Throws MeshError naming the file when it is larger, corrupt or unreadable.
std::string read_decompressed(const std::string& path, uint64_t max_bytes);

// Extracts the archive's regular members below a new private folder (in $TMPDIR) and lists
// them as a folder; every item's source becomes ARCHIVE/member. Members with unsafe names,
// links and members over the size limit are not extracted; a mesh among them is an item with a
// refusal. Throws MeshError naming the archive (and member) when it cannot be read.
InputList list_archive(const std::string& archive, const ListOptions& options);

// Every mesh file below `folder` (sorted), uid = the path below it.
std::vector<InputItem> scan_folder(const std::filesystem::path& folder);

// The folder a scan of `folder` takes uids from when it is laid out as the `objaverse` package
// downloads (object-paths.json.gz in it, or in its parent when it is glbs/), else nothing.
std::optional<std::filesystem::path> objaverse_root(const std::filesystem::path& folder);
// Sets uid (from object-paths.json.gz) and metadata (metadata/GROUP.json.gz) of the items of a
// scan of a folder at or below `root`; `columns` gains the metadata field names.
void apply_objaverse_layout(const std::filesystem::path& root, std::vector<InputItem>& items, std::vector<std::string>& columns);

// A manifest file (text lines, .jsonl or .csv). `csv` and `columns` say how its metadata is laid out.
InputList read_manifest(const std::filesystem::path& manifest);

// Joins each table's rows into the items' metadata by uid (later tables override earlier
// fields); `columns` gains the new field names.
void join_metadata(const std::vector<std::string>& tables, std::vector<InputItem>& items, std::vector<std::string>& columns);

// Adds `name` to `columns` unless it is there.
void add_column(std::vector<std::string>& columns, const std::string& name);

}  // namespace edgebench::inputs
