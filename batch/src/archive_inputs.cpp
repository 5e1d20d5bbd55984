// Archives as inputs (libarchive): what a file is by its first bytes, decompressing a single
// compressed file, and extracting an archive's members to list them as a folder.
#include <archive.h>
#include <archive_entry.h>
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>

#include "edgebench/batch/path_text.h"
#include "edgebench/core/mesh.h"
#include "edgebench/load/load.h"
#include "input_sources.h"

namespace edgebench::inputs {
namespace fs = std::filesystem;
namespace {

using Archive = std::unique_ptr<archive, int (*)(archive*)>;

bool starts_with(const std::string& s, std::string_view magic, size_t at = 0) {
  return s.size() >= at + magic.size() && std::string_view(s).substr(at, magic.size()) == magic;
}

// The compression filter a file starts with, or "".
std::string compression_of(const std::string& head) {
  if (starts_with(head, "\x1f\x8b")) return "gzip";
  if (starts_with(head, "BZh")) return "bzip2";
  if (starts_with(head, std::string_view("\xfd" "7zXZ\0", 6))) return "xz";
  if (starts_with(head, "\x28\xb5\x2f\xfd")) return "zstd";
  return "";
}

// Whether libarchive reads a tar (or zip) header from the file: a compressed tar is only
// known by decompressing its first block.
bool opens_as_archive(const std::string& path) {
  Archive a(archive_read_new(), archive_read_free);
  archive_read_support_filter_all(a.get());
  archive_read_support_format_tar(a.get());
  archive_read_support_format_zip(a.get());
  if (archive_read_open_filename(a.get(), path.c_str(), 1 << 16) != ARCHIVE_OK) return false;
  archive_entry* e = nullptr;
  const int r = archive_read_next_header(a.get(), &e);
  return r == ARCHIVE_OK || r == ARCHIVE_WARN || (r == ARCHIVE_EOF && archive_format(a.get()) != 0);
}

// A member name made safe to extract: "./" and empty parts dropped; "" when it is absolute or
// climbs ("..") out of the archive.
std::string safe_member_name(const std::string& name) {
  if (name.empty() || name[0] == '/') return "";
  fs::path out;
  for (const fs::path& part : fs::path(name)) {
    if (part == "..") return "";
    if (part == "." || part.empty()) continue;
    out /= part;
  }
  return out.generic_string();
}

// The extraction folder; removed (with everything in it) when the last InputList copy goes.
std::shared_ptr<void> make_extraction_folder(std::string& path) {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/edgebench-archive-XXXXXX";
  if (!::mkdtemp(pattern.data())) throw MeshError(pattern + ": cannot create a folder to extract the archive into (" + std::strerror(errno) + ")");
  path = pattern;
  return std::shared_ptr<void>(new std::string(pattern), [](void* p) {
    auto* folder = static_cast<std::string*>(p);
    std::error_code ec;
    fs::remove_all(*folder, ec);
    delete folder;
  });
}

// Copies the current member's data to `to`; false (file removed) when it exceeds `limit` bytes.
bool extract_member(archive* a, const std::string& archive_path, const std::string& member, const fs::path& to, uint64_t limit) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);  // fails where an earlier member is a file of that name
  if (ec) throw MeshError(archive_path + ": member " + printable_name(member) + ": cannot extract (" + ec.message() + ")");
  const int fd = ::open(to.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) throw MeshError(to.string() + ": cannot extract " + archive_path + "/" + member + " (" + std::strerror(errno) + ")");
  uint64_t total = 0;
  char buffer[1 << 16];
  bool fits = true;
  for (;;) {
    const la_ssize_t n = archive_read_data(a, buffer, sizeof buffer);
    if (n < 0) {
      ::close(fd);
      throw MeshError(archive_path + ": member " + printable_name(member) + ": " + archive_error_string(a));
    }
    if (n == 0) break;
    total += uint64_t(n);
    if (total > limit) {
      fits = false;
      break;
    }
    for (la_ssize_t done = 0; done < n;) {
      const ssize_t w = ::write(fd, buffer + done, size_t(n - done));
      if (w < 0) {
        const int err = errno;
        ::close(fd);
        throw MeshError(to.string() + ": cannot extract " + archive_path + "/" + printable_name(member) + " (" + std::strerror(err) + ")");
      }
      done += w;
    }
  }
  if (::close(fd) != 0) throw MeshError(to.string() + ": cannot extract (" + std::string(std::strerror(errno)) + ")");
  if (!fits) fs::remove(to);
  return fits;
}

}  // namespace

Sniffed sniff_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(path + ": cannot open");
  std::string head(1 << 16, '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(size_t(in.gcount()));
  if (starts_with(head, "PK\x03\x04") || starts_with(head, "PK\x05\x06")) return {FileKind::kArchive, "zip"};
  if (starts_with(head, "ustar", 257)) return {FileKind::kArchive, "tar"};
  if (starts_with(head, "7z\xbc\xaf\x27\x1c")) return {FileKind::kArchive, "7z"};
  if (starts_with(head, "Rar!")) return {FileKind::kArchive, "rar"};
  if (const std::string filter = compression_of(head); !filter.empty()) {
    if (opens_as_archive(path)) return {FileKind::kArchive, "tar"};
    return {FileKind::kCompressed, filter};
  }
  if (head.find('\0') != std::string::npos)  // an old (v7) tar has no "ustar" magic
    return opens_as_archive(path) ? Sniffed{FileKind::kArchive, "tar"} : Sniffed{FileKind::kBinary, "it holds NUL bytes"};
  return {FileKind::kText, ""};
}

std::string read_decompressed(const std::string& path, uint64_t max_bytes) {
  Archive a(archive_read_new(), archive_read_free);
  archive_read_support_filter_all(a.get());
  archive_read_support_format_raw(a.get());
  archive_entry* e = nullptr;
  if (archive_read_open_filename(a.get(), path.c_str(), 1 << 16) != ARCHIVE_OK || archive_read_next_header(a.get(), &e) != ARCHIVE_OK)
    throw MeshError(path + ": cannot read (" + std::string(archive_error_string(a.get()) ? archive_error_string(a.get()) : "?") + ")");
  std::string out;
  char buffer[1 << 16];
  for (la_ssize_t n; (n = archive_read_data(a.get(), buffer, sizeof buffer)) != 0;) {
    if (n < 0) throw MeshError(path + ": corrupt compressed data (" + std::string(archive_error_string(a.get())) + ")");
    if (out.size() + size_t(n) > max_bytes)
      throw MeshError(path + ": more than " + std::to_string(max_bytes >> 20) + " MiB once decompressed");
    out.append(buffer, size_t(n));
  }
  return out;
}

InputList list_archive(const std::string& archive_path, const ListOptions& options) {
  InputList list;
  std::string root;
  list.extracted = make_extraction_folder(root);
  const auto start = std::chrono::steady_clock::now();
  if (!options.quiet) std::fprintf(stderr, "extracting %s into %s ...\n", printable_name(archive_path).c_str(), root.c_str());
  uint64_t extracted_bytes = 0;
  size_t extracted_files = 0;
  Archive a(archive_read_new(), archive_read_free);
  archive_read_support_filter_all(a.get());
  archive_read_support_format_tar(a.get());
  archive_read_support_format_zip(a.get());
  if (archive_read_open_filename(a.get(), archive_path.c_str(), 1 << 16) != ARCHIVE_OK)
    throw MeshError(archive_path + ": cannot open the archive (" + std::string(archive_error_string(a.get())) + ")");
  std::vector<InputItem> refused;  // mesh members that are not extracted, and why
  archive_entry* e = nullptr;
  for (int r; (r = archive_read_next_header(a.get(), &e)) != ARCHIVE_EOF;) {
    if (r != ARCHIVE_OK && r != ARCHIVE_WARN)
      throw MeshError(archive_path + ": corrupt archive (" + std::string(archive_error_string(a.get())) + ")");
    const std::string name = archive_entry_pathname(e) ? archive_entry_pathname(e) : "";
    const std::string safe = safe_member_name(name);
    const bool mesh = is_mesh_file_for_scan(name);
    const auto refuse = [&](const std::string& why) {
      if (mesh) refused.push_back({name, (fs::path(root) / "refused" / safe).string(), why, archive_path + "/" + name, {}});
    };
    const auto type = archive_entry_filetype(e);
    if (type == AE_IFDIR) continue;
    if (safe.empty()) refuse("an archive member whose name leads out of the archive");
    else if (type != AE_IFREG || archive_entry_hardlink(e)) refuse("an archive member that is a link (not followed)");
    else if (archive_entry_size_is_set(e) && uint64_t(archive_entry_size(e)) > options.max_member_bytes)
      refuse("an archive member larger than " + std::to_string(options.max_member_bytes) + " bytes");
    else if (!extract_member(a.get(), archive_path, name, fs::path(root) / safe, options.max_member_bytes))
      refuse("an archive member larger than " + std::to_string(options.max_member_bytes) + " bytes");
    else
      ++extracted_files, extracted_bytes += uint64_t(archive_entry_size(e));
  }
  if (!options.quiet)
    std::fprintf(stderr, "extracted %zu files (%.1f MB) of %s in %.1f s\n", extracted_files, double(extracted_bytes) / 1e6,
                 printable_name(archive_path).c_str(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  std::vector<InputItem> items = scan_folder(root);
  if (const auto layout = objaverse_root(root)) {
    apply_objaverse_layout(*layout, items, list.columns);
    list.adapter = "objaverse";
  }
  for (InputItem& item : items) {
    const std::string member = fs::path(item.path).lexically_relative(root).generic_string();
    item.source = archive_path + "/" + member;
  }
  items.insert(items.end(), refused.begin(), refused.end());
  std::stable_sort(items.begin(), items.end(), [](const InputItem& x, const InputItem& y) { return x.source < y.source; });
  if (items.empty()) throw MeshError(archive_path + ": no mesh file in this archive (nothing to do)");
  list.items = std::move(items);
  return list;
}

}  // namespace edgebench::inputs
