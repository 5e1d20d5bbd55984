// What a batch command (prep, render) reads: a folder (searched recursively), a manifest, or
// one mesh file.
#pragma once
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
  std::string path;
  std::string refusal;  // non-empty: why the input is not read (it still goes to the failure log)
};

struct ListOptions {
  // A file in a scanned folder that is a symlink to something outside the folder is refused
  // ("a symlink leading out of the input folder") unless this is set. Manifests name their
  // files explicitly and are not checked.
  bool follow_symlinks = false;
};

// A folder: every mesh file below it, sorted by path. A mesh file: that file alone (uid = its
// file name). A manifest (any other file): one input per line, `PATH` or `PATH<TAB>UID`, `#`
// comments; or JSON Lines `{"uid": ..., "path": ...}` (.jsonl). Relative manifest paths are
// relative to the manifest's folder. Without a uid, a relative PATH is its own uid and an
// absolute one gives its file name (so /a/x.obj has the uid x.obj listed alone or in a manifest).
// Throws MeshError for a missing input, a malformed manifest line (naming the line), or an
// input that lists nothing (a folder without mesh files, an empty manifest: exit 1, not a run
// that did nothing and says it succeeded).
std::vector<InputItem> list_inputs(const std::string& folder_manifest_or_mesh, const ListOptions& options = {});

}  // namespace edgebench
