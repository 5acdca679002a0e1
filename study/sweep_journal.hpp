// The sweep's commit log: each finished run is one line appended with a single write() to a
// journal of its own process (DIR/journal/<writer>.<attempt>.log), holding the runs.csv row, its
// wall time and a checksum. A process killed mid-write leaves at most one torn last line, which
// the checksum rejects; --resume reruns exactly the points without a whole line.
#pragma once

#include <filesystem>
#include <map>
#include <mutex>
#include <string>

namespace shoal {

struct JournalEntry {
    long index = 0;
    std::string row;  // the runs.csv row, no newline
    double wall_seconds = 0;
};

class JournalWriter {
  public:
    // Opens a new journal file for `writer` ("main", "rank-3") in dir/journal/.
    JournalWriter(const std::filesystem::path& dir, const std::string& writer);
    ~JournalWriter();
    JournalWriter(const JournalWriter&) = delete;
    JournalWriter& operator=(const JournalWriter&) = delete;
    void append(const JournalEntry& e);  // thread-safe; throws std::runtime_error on I/O failure
    void sync();                         // fsync: durable beyond the process, too

  private:
    std::mutex mutex_;
    int fd_ = -1;
    std::string path_;
};

// Every whole, checksummed line of every journal in dir/journal/, by index. The same index twice
// with different rows means two different sweeps wrote here: std::runtime_error.
std::map<long, JournalEntry> read_journals(const std::filesystem::path& dir);

// FNV-1a, 64 bits: the journal's line checksum and the spec's fingerprint.
std::uint64_t fnv1a(const std::string& text);
std::string hex64(std::uint64_t x);

}  // namespace shoal
