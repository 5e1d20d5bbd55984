// Whole files in and out: the one reader and the one atomic writer every library uses.
#pragma once
#include <string>
#include <string_view>

namespace edgebench {

// The file's bytes. Throws MeshError("<path>: cannot open") when it cannot be opened.
std::string read_whole_file(const std::string& path);

// Writes `<path>.tmp`, then renames it to `path`: a reader never sees half a file. Throws
// MeshError naming the file when the write fails (disk full, file-size limit).
void write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace edgebench
