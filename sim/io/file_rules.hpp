// What shoal may read and write (docs/security.md, "Files"). Every file it reads goes through
// read_regular_file: a regular file only (never a device, a FIFO or a folder, which could be
// read without end or block), of at most a limit of bytes. Every file it writes is first
// checked by check_write_target: a target that exists must be a regular file, so that neither a
// save nor an autosave's rename can replace a device node, a FIFO, a folder or a symbolic link.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace shoal {

// The largest files each reader accepts. A mission is no larger than an API body, so that
// whatever a file can hold a PUT /mission can too, and the other way round.
inline constexpr std::size_t kMaxMissionFileBytes = std::size_t{1} << 20;
inline constexpr std::size_t kMaxSweepSpecBytes = std::size_t{1} << 20;
// A sweep's journal and tables: one row per run, and a sweep has at most kMaxSweepPoints runs.
inline constexpr std::size_t kMaxTableFileBytes = std::size_t{256} << 20;
inline constexpr std::size_t kMaxSampleFileBytes = std::size_t{256} << 20;
// A recording: an 800 s session of fleet-10000 with every sample is about 9 GB.
inline constexpr std::size_t kMaxRecordingBytes = std::size_t{64} << 30;

// A file that may not be read or written, for the reason given. The message names the file.
struct FileRefused : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The whole file. Throws FileRefused ("<what> PATH: not a regular file (a character device)",
// "... is 5000000 bytes, more than the 1048576 a <what> may have") or, for an I/O error, a
// FileRefused with the system's reason. `what` names the kind of file ("mission", "sweep spec").
std::string read_regular_file(const std::string& path, std::size_t limit, std::string_view what);

// The size of a regular file that a reader will stream (a recording), after the same checks.
std::size_t regular_file_size(const std::string& path, std::size_t limit, std::string_view what);

// Throws FileRefused when `path` exists and is not a regular file (symbolic links included, so a
// rename over one cannot silently replace the link). Nothing at `path` is fine.
void check_write_target(const std::string& path);

// The temporary files that write_file_durably (sim/io/durable_file.hpp) leaves beside `path`
// when it is killed between creating and renaming one ("PATH.tmp.PID.N" of a process that no
// longer runs) are removed. Returns how many were.
int remove_leftover_temporaries(const std::string& path);

}  // namespace shoal
