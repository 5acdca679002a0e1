#include "study/sweep_journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/io/file_rules.hpp"

namespace shoal {

namespace fs = std::filesystem;

std::uint64_t fnv1a(const std::string& text) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : text) {
        h ^= c;
        h *= 0x100000001b3ULL;
    }
    return h;
}

std::string hex64(std::uint64_t x) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(x));
    return buf;
}

namespace {
[[noreturn]] void io_error(const std::string& what, const std::string& path) {
    throw std::runtime_error("cannot " + what + " " + path + ": " + std::strerror(errno));
}

void write_all(int fd, const std::string& text, const std::string& path) {
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) io_error("write", path);
        done += static_cast<std::size_t>(n);
    }
}
}  // namespace

JournalWriter::JournalWriter(const fs::path& dir, const std::string& writer) {
    fs::create_directories(dir / "journal");
    // A new file per attempt: a resumed sweep never appends after a torn line.
    for (int attempt = 0;; ++attempt) {
        path_ = (dir / "journal" / (writer + "." + std::to_string(attempt) + ".log")).string();
        fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644);
        if (fd_ >= 0) return;
        if (errno != EEXIST) io_error("create", path_);
    }
}

JournalWriter::~JournalWriter() {
    if (fd_ >= 0) {
        ::fsync(fd_);
        ::close(fd_);
    }
}

void JournalWriter::append(const JournalEntry& e) {
    char wall[32];
    std::snprintf(wall, sizeof wall, "%.6f", e.wall_seconds);
    const std::string line = e.row + '\t' + wall + '\t' + hex64(fnv1a(e.row)) + '\n';
    const std::lock_guard<std::mutex> lock(mutex_);
    write_all(fd_, line,
              path_);  // one write for a line: a kill leaves it whole or torn, never mixed
}

void JournalWriter::sync() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (::fsync(fd_) != 0) io_error("sync", path_);
}

std::map<long, JournalEntry> read_journals(const fs::path& dir) {
    std::map<long, JournalEntry> entries;
    if (!fs::is_directory(dir / "journal")) return entries;
    for (const auto& file : fs::directory_iterator(dir / "journal")) {
        if (file.path().extension() != ".log") continue;
        const std::string text =
            read_regular_file(file.path().string(), kMaxTableFileBytes, "sweep journal");
        std::size_t start = 0;
        for (std::size_t end; (end = text.find('\n', start)) != std::string::npos;
             start = end + 1) {
            const std::string line = text.substr(start, end - start);
            const std::size_t t2 = line.rfind('\t');
            const std::size_t t1 =
                t2 == std::string::npos || t2 == 0 ? std::string::npos : line.rfind('\t', t2 - 1);
            if (t1 == std::string::npos) continue;
            JournalEntry e;
            e.row = line.substr(0, t1);
            if (hex64(fnv1a(e.row)) != line.substr(t2 + 1)) continue;  // torn or damaged: rerun it
            e.wall_seconds = std::strtod(line.c_str() + t1 + 1, nullptr);
            const auto r = std::from_chars(e.row.data(), e.row.data() + e.row.size(), e.index);
            if (r.ec != std::errc()) continue;
            const auto [it, added] = entries.emplace(e.index, e);
            if (!added && it->second.row != e.row) {
                throw std::runtime_error(file.path().string() + ": run " + std::to_string(e.index) +
                                         " was recorded twice with different results");
            }
        }
    }
    return entries;
}

}  // namespace shoal
