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
    return name_problem(name, "mission", ".json");
}

std::string MissionsFolder::name_problem(std::string_view name, std::string_view kind,
                                         std::string_view ending) {
    const std::string a = "a " + std::string(kind) + " name";
    if (name.empty()) return a + " may not be empty";
    if (name.size() > kMaxMissionNameBytes)
        return a + " is at most " + std::to_string(kMaxMissionNameBytes) + " bytes";
    for (const char c : name) {
        if (c == '/' || c == '\\')
            return a + " may not contain '" + c +
                   "': the console reaches only files in its missions folder";
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
            return a + " may not contain control characters";
    }
    if (name.front() == '.') return a + " may not start with '.'";
    if (name.find("..") != std::string_view::npos) return a + " may not contain '..'";
    if (!ending.empty() && (name.size() <= ending.size() || !name.ends_with(ending)))
        return a + " ends in " + std::string(ending);
    return "";
}

std::string MissionsFolder::checked_path(std::string_view name, std::string_view kind,
                                         std::string_view ending) const {
    const std::string problem = name_problem(name, kind, ending);
    if (!problem.empty())
        throw FileRefused(std::string(kind) + " \"" + std::string(name) + "\": " + problem);
    const std::string path = folder_ + "/" + std::string(name);
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
        throw FileRefused(std::string(kind) + " " + std::string(name) +
                          ": is a symbolic link; the console follows none out of " + folder_);
    return path;
}

std::string MissionsFolder::path_of(std::string_view name) const {
    return checked_path(name, "mission", ".json");
}

std::string MissionsFolder::run_path(std::string_view name) const {
    const std::string path = checked_path(name, "run", "");
    struct stat st {};
    const std::string table = path + "/timeseries.csv";  // a folder's table may not lead out either
    if (::lstat(table.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
        throw FileRefused("run " + std::string(name) +
                          ": its timeseries.csv is a symbolic link; the console follows none");
    return path;
}

void MissionsFolder::write_table(std::string_view name, std::string_view text) const {
    write_file_durably(checked_path(name, "table", ".csv"), text);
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
