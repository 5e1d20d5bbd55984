// What a batch command (prep, render) reads: a folder (searched recursively), a manifest, an
// archive, or one mesh file; and the metadata that comes with each input.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace edgebench {

// The one symlink rule of every command that reads a folder (prep, render, stats, table1, eval):
// why `path`, found below `folder`, is not read ("a symlink leading out of the input folder
// ..."), or "" when it is a plain file or a symlink that stays inside. Cost: one lstat, and a
// path resolution for a symlink.
std::string symlink_refusal(const std::string& folder, const std::string& path);

// Every file below `folder` that is_mesh_file_for_scan (load.h) accepts, sorted by path.
std::vector<std::string> list_mesh_files(const std::string& folder);

struct InputItem {
  std::string uid;   // stable name of the input (folder: path below it; file: its name; manifest: below)
  std::string path;  // the file that is read
  std::string refusal;  // non-empty: why the input is not read (it still goes to the failure log)
  std::string source;   // what outputs call the file when it is not `path` ("ARCHIVE/member"); see source_path
  std::string metadata; // a JSON object's text: the manifest's columns besides uid and path, and joined
                        // metadata (adapters, --metadata); "" when there is none
  const std::string& source_path() const { return source.empty() ? path : source; }
};

struct ListOptions {
  // A file in a scanned folder that is a symlink to something outside the folder is refused
  // ("a symlink leading out of the input folder") unless this is set. Manifests name their
  // files explicitly and are not checked.
  bool follow_symlinks = false;
  // Tables joined by uid into every input's metadata (CSV with a header holding `uid`, a
  // headerless two-column `uid,caption` CSV as Cap3D ships it, or JSON Lines with "uid").
  std::vector<std::string> metadata_files;
  // Archive members above this many bytes are not extracted (a mesh member is refused by name).
  uint64_t max_member_bytes = 512ull << 20;
  // Extracting an archive says so on stderr (where to, then how much and how long) unless set.
  bool quiet = false;
};

// What list_input_table found: the inputs, and how their metadata is laid out (the status
// table of prep follows it). Owns the folder an archive was extracted into: keep it alive
// while the inputs are read (its destructor removes the folder).
struct InputList {
  std::vector<InputItem> items;
  std::vector<std::string> columns;  // metadata column names, in the manifest's order then the joins'
  bool csv = false;                  // the input was a CSV manifest: tables about it are CSV too
  std::string adapter;               // "" | "objaverse" | "trellis": the layout that was recognised
  std::shared_ptr<void> extracted;   // the archive's extraction folder, removed with the last copy
};

// A folder: every mesh file below it, sorted by path; a folder laid out as the `objaverse`
// package downloads it (object-paths.json.gz beside glbs/, or glbs/ itself) takes each uid from
// object-paths.json.gz and its fields from metadata/*.json.gz. A mesh file: that file alone
// (uid = its file name). An archive (tar, tar.gz, tar.bz2, tar.xz, zip; recognised by content):
// extracted into a private folder below $TMPDIR, then listed as that folder, the uid being the
// member path and the source ARCHIVE/member. A manifest (any other text file): one input per
// line, `PATH` or `PATH<TAB>UID`, `#` comments; JSON Lines `{"uid": ..., "path": ..., ...}`
// (.jsonl); CSV with a header (.csv) holding `path` (or TRELLIS's `local_path`) and optionally
// `uid` (TRELLIS: `sha256`). Any other field of a JSONL or CSV line is the input's metadata.
// Relative manifest paths are relative to the manifest's folder. Without a uid, a relative PATH
// is its own uid and an absolute one gives its file name (so /a/x.obj has the uid x.obj listed
// alone or in a manifest). Throws MeshError for a missing input, a malformed manifest line
// (naming the line), a compressed or binary file that is none of these (by name, with what it
// is), or an input that lists nothing (a folder without mesh files, an empty manifest: exit 1,
// not a run that did nothing and says it succeeded).
InputList list_input_table(const std::string& folder_manifest_archive_or_mesh, const ListOptions& options = {});

// list_input_table's items, for inputs that are not archives (an archive's extracted files
// would be removed on return: use list_input_table for those).
std::vector<InputItem> list_inputs(const std::string& folder_manifest_or_mesh, const ListOptions& options = {});

}  // namespace edgebench
