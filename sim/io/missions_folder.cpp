#include "sim/io/missions_folder.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "sim/io/durable_file.hpp"
#include "sim/io/file_rules.hpp"

namespace shoal {

MissionsFolder::MissionsFolder(const std::string& folder) {
    std::error_code error;
    const std::filesystem::path canonical = std::filesystem::canonical(folder, error);
    if (error || !std::filesystem::is_directory(canonical, error))
        throw FileRefused("missions folder " + folder + ": not an existing folder");
    folder_ = canonical.string();
}

std::string MissionsFolder::name_problem(std::string_view name) {
    if (name.empty()) return "a mission name may not be empty";
    if (name.size() > kMaxMissionNameBytes)
        return "a mission name is at most " + std::to_string(kMaxMissionNameBytes) + " bytes";
    for (const char c : name) {
        if (c == '/' || c == '\\')
            return std::string("a mission name may not contain '") + c +
                   "': the console opens and saves only in its missions folder";
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
            return "a mission name may not contain control characters";
    }
    if (name.front() == '.') return "a mission name may not start with '.'";
    if (name.find("..") != std::string_view::npos) return "a mission name may not contain '..'";
    if (name.size() <= 5 || name.substr(name.size() - 5) != ".json")
        return "a mission name ends in .json";
    return "";
}

std::string MissionsFolder::path_of(std::string_view name) const {
    const std::string problem = name_problem(name);
    if (!problem.empty()) throw FileRefused("mission \"" + std::string(name) + "\": " + problem);
    const std::string path = folder_ + "/" + std::string(name);
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
        throw FileRefused("mission " + std::string(name) +
                          ": is a symbolic link; the console follows none out of " + folder_);
    return path;
}

std::string MissionsFolder::name_of(const std::string& path) const {
    if (path.empty()) return "";
    const std::filesystem::path file(path);
    std::error_code error;
    const std::filesystem::path parent = std::filesystem::canonical(
        file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path(), error);
    const std::string name = file.filename().string();
    if (error || parent.string() != folder_ || !name_problem(name).empty()) return "";
    return name;
}

std::string MissionsFolder::read(std::string_view name) const {
    return read_regular_file(path_of(name), kMaxMissionFileBytes, "mission");
}

void MissionsFolder::write(std::string_view name, std::string_view text) const {
    write_file_durably(path_of(name), text);
}

}  // namespace shoal
