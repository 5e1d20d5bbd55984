// The folder scan behind list_inputs. Its time is serial time before any input is processed
// (~5 system calls per directory: 26 ms for the corpus's 949 directories on one thread of this
// VM), so the directories of the first two levels are read as TBB tasks in the caller's arena
// and each one below is walked by one recursive iterator (whose per-entry cost is lower than a
// task per directory: 38 ms on one thread).
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for_each.h>

#include <algorithm>
#include <filesystem>

#include "edgebench/batch/inputs.h"
#include "edgebench/load/load.h"

namespace edgebench {
namespace fs = std::filesystem;
namespace {

struct Directory {
  fs::path path;
  int depth = 0;
};

constexpr int kTaskLevels = 2;

// Like recursive_directory_iterator without follow_directory_symlink: a symlink to a file is
// listed, a symlink to a directory is not entered; a directory that cannot be read is skipped.
template <class Iterator, class OnDirectory>
void scan(const fs::path& dir, std::vector<std::string>& files, OnDirectory on_directory) {
  std::error_code ec;
  for (Iterator it(dir, fs::directory_options::skip_permission_denied, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (it->is_directory(type_ec) && !it->is_symlink(type_ec))
      on_directory(it->path());
    else if (it->is_regular_file(type_ec) && is_mesh_file_for_scan(it->path().string()))
      files.push_back(it->path().string());
  }
}

}  // namespace

std::vector<std::string> list_mesh_files(const std::string& folder) {
  tbb::enumerable_thread_specific<std::vector<std::string>> found;
  auto visit = [&](const Directory& d, tbb::feeder<Directory>& feeder) {
    std::vector<std::string>& files = found.local();
    if (d.depth < kTaskLevels)
      scan<fs::directory_iterator>(d.path, files, [&](const fs::path& sub) { feeder.add({sub, d.depth + 1}); });
    else
      scan<fs::recursive_directory_iterator>(d.path, files, [](const fs::path&) {});
  };
  const Directory roots[] = {{fs::path(folder), 0}};
  tbb::parallel_for_each(std::begin(roots), std::end(roots), visit);
  std::vector<std::string> files;
  for (auto& part : found) files.insert(files.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace edgebench
