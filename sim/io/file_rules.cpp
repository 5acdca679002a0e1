#include "sim/io/file_rules.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace shoal {

namespace {

std::string kind_of(mode_t mode) {
    if (S_ISDIR(mode)) return "a folder";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISSOCK(mode)) return "a socket";
    if (S_ISLNK(mode)) return "a symbolic link";
    return "not a regular file";
}

[[noreturn]] void refuse_file(std::string_view what, const std::string& path,
                              const std::string& why) {
    throw FileRefused(std::string(what) + " " + path + ": " + why);
}

std::string system_reason() {
    return std::strerror(errno);
}

std::string too_big(std::size_t size, std::size_t limit, std::string_view what) {
    return "is " + std::to_string(size) + " bytes, more than the " + std::to_string(limit) + " a " +
           std::string(what) + " may have";
}

// An open descriptor on a regular file of at most `limit` bytes. O_NONBLOCK so that opening a
// FIFO cannot wait for a writer; fstat on the descriptor, so that what is checked is what is read.
int open_regular(const std::string& path, std::size_t limit, std::string_view what,
                 std::size_t& size) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) refuse_file(what, path, "cannot open: " + system_reason());
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        const std::string why = system_reason();
        ::close(fd);
        refuse_file(what, path, "cannot read: " + why);
    }
    if (!S_ISREG(st.st_mode)) {
        ::close(fd);
        refuse_file(what, path,
                    "cannot open: it is " + kind_of(st.st_mode) + ", not a regular file");
    }
    size = static_cast<std::size_t>(st.st_size);
    if (size > limit) {
        ::close(fd);
        refuse_file(what, path, too_big(size, limit, what));
    }
    return fd;
}

}  // namespace

std::string read_regular_file(const std::string& path, std::size_t limit, std::string_view what) {
    std::size_t size = 0;
    const int fd = open_regular(path, limit, what, size);
    std::string text(size, '\0');
    std::size_t done = 0;
    // One byte past the limit is read for, so that a file that grew since fstat is still refused.
    for (;;) {
        if (done == text.size()) {
            if (text.size() > limit) break;
            text.resize(std::min(limit + 1, text.size() + 65536));
        }
        const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const std::string why = system_reason();
            ::close(fd);
            refuse_file(what, path, "cannot read: " + why);
        }
        if (n == 0) break;
        done += static_cast<std::size_t>(n);
    }
    ::close(fd);
    if (done > limit) refuse_file(what, path, too_big(done, limit, what));
    text.resize(done);
    return text;
}

std::size_t regular_file_size(const std::string& path, std::size_t limit, std::string_view what) {
    std::size_t size = 0;
    ::close(open_regular(path, limit, what, size));
    return size;
}

void check_write_target(const std::string& path) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) {
        if (errno == ENOENT) return;
        refuse_file("cannot write", path, system_reason());
    }
    if (!S_ISREG(st.st_mode))
        refuse_file("cannot write", path,
                    "it is " + kind_of(st.st_mode) + "; shoal writes only regular files");
}

int remove_leftover_temporaries(const std::string& path) {
    namespace fs = std::filesystem;
    const fs::path target(path);
    const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
    const std::string prefix = target.filename().string() + ".tmp.";
    int removed = 0;
    std::error_code error;
    for (const fs::directory_entry& e : fs::directory_iterator(folder, error)) {
        const std::string name = e.path().filename().string();
        if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
        // PATH.tmp.PID.N: only a process that no longer runs leaves one behind for good.
        const std::string rest = name.substr(prefix.size());
        const std::size_t dot = rest.find('.');
        if (dot == std::string::npos || dot == 0) continue;
        const std::string pid = rest.substr(0, dot), count = rest.substr(dot + 1);
        if (pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
        if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos) continue;
        const long owner = std::stol(pid);
        if (owner == ::getpid() || ::kill(static_cast<pid_t>(owner), 0) == 0 || errno != ESRCH)
            continue;
        if (!e.is_regular_file(error) || e.is_symlink(error)) continue;
        if (fs::remove(e.path(), error)) ++removed;
    }
    return removed;
}

}  // namespace shoal
