// A whole file as bytes, read and written, for the tests that corrupt or compare files byte for
// byte; and a per-process path in the temporary folder for them.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace shoal {

inline std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() /
            ("shoal-test-" + std::to_string(::getpid()) + "-" + name))
        .string();
}

inline std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

inline void spit(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

}  // namespace shoal
