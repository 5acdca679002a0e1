// Writing a file so that a crash at any moment leaves either the old file or the whole new one:
// a temporary file beside it, fsync, rename over the target, fsync of the folder (POSIX rename
// is atomic; the fsyncs make it survive a power cut, not just a kill -9).
#pragma once

#include <string>
#include <string_view>

namespace shoal {

// Throws std::runtime_error naming the file and the system's reason, and FileRefused
// (sim/io/file_rules.hpp) when the target exists and is not a regular file.
void write_file_durably(const std::string& path, std::string_view text);

}  // namespace shoal
