// The one folder a served console opens and saves missions in (`shoal serve --missions-dir`,
// by default the mission's own folder). A browser user names a file; the folder turns the name
// into a path only when it cannot lead anywhere else (docs/security.md, "Files"):
//   - a name, not a path: no separator, no "..", no leading dot, no control character, ending in
//     ".json", at most kMaxMissionNameBytes;
//   - never through a symbolic link (opening refuses one; saving never replaces one);
//   - never a non-regular file, and never more than kMaxMissionFileBytes.
// The desktop window does not use it: a local user opens and saves any path they may.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "sim/io/file_rules.hpp"

namespace shoal {

inline constexpr std::size_t kMaxMissionNameBytes = 128;

class MissionsFolder {
  public:
    // Throws FileRefused when `folder` is not an existing folder.
    explicit MissionsFolder(const std::string& folder);

    const std::string& folder() const { return folder_; }
    // The name under which the folder holds the file at `path`; empty when it lies elsewhere.
    std::string name_of(const std::string& path) const;

    // The mission file's text. Throws FileRefused naming the reason (a bad name, a link, not a
    // regular file, too large, cannot be read).
    std::string read(std::string_view name) const;
    // Writes `text` durably as the named file. Throws FileRefused, or std::runtime_error for an
    // I/O error.
    void write(std::string_view name, std::string_view text) const;

    // Empty when `name` may be used, else why not ("a mission name may not contain '/'").
    static std::string name_problem(std::string_view name);

    // A run to compare with (docs/console.md, "Compare runs"): "NAME.mcap", a recording, or
    // "NAME", a `shoal run --out` folder, both directly in the folder and under the same rules
    // as a mission's name. Its path, which may hold nothing; throws FileRefused naming the
    // reason (a bad name, a symbolic link).
    std::string run_path(std::string_view name) const;
    // Writes a plot's CSV ("NAME.csv") durably in the folder, under the same rules.
    void write_table(std::string_view name, std::string_view text) const;

  private:
    // `kind` says what a name is for ("mission", "run"); `ending` what it must end in, if any.
    static std::string name_problem(std::string_view name, std::string_view kind,
                                    std::string_view ending);
    std::string checked_path(std::string_view name, std::string_view kind,
                             std::string_view ending) const;
    std::string path_of(std::string_view name) const;
    std::string folder_;
};

}  // namespace shoal
