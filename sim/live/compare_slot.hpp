// The run the console's plots compare with (docs/console.md, "Compare runs"): at most one
// overlay (sim/report/run_overlay.hpp), shared by the console, the HTTP API and the command
// line. Loading is all-or-nothing: the overlay shown is replaced only by one that loaded whole
// and shares a vehicle with the run; a refusal leaves it as it was.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "sim/io/missions_folder.hpp"
#include "sim/report/run_overlay.hpp"

namespace shoal {

class CompareSlot {
  public:
    // Reads a recording (record/recording_overlay.hpp; sim/ does not read MCAP itself).
    using RecordingReader = std::function<RunOverlay(const std::string& path, std::string name)>;

    // With a folder, load() takes only names in it (MissionsFolder::run_path: a served console
    // and the API); without one, any path the user may read (the desktop window).
    CompareSlot(RecordingReader recording, std::optional<MissionsFolder> folder);

    // Loads `run` (a name in the folder, or a path without one): a NAME.mcap recording or a
    // `shoal run --out` folder, compared with a run whose followers are `fleet`. Throws
    // OverlayRefused (its code says why) and keeps the overlay shown.
    std::shared_ptr<const RunOverlay> load(const std::string& run,
                                           const std::vector<std::string>& fleet);
    // A path, whatever the folder (the command line's --compare-with: the local user's file).
    std::shared_ptr<const RunOverlay> load_path(const std::string& path,
                                                const std::vector<std::string>& fleet);
    void clear();

    std::shared_ptr<const RunOverlay> current() const;
    std::uint64_t serial() const;  // bumps at every load and clear
    const std::optional<MissionsFolder>& folder() const { return folder_; }

  private:
    std::shared_ptr<const RunOverlay> read(const std::string& path, const std::string& shown,
                                           const std::vector<std::string>& fleet) const;
    void show(std::shared_ptr<const RunOverlay> overlay);

    RecordingReader recording_;
    std::optional<MissionsFolder> folder_;
    mutable std::mutex mutex_;
    std::shared_ptr<const RunOverlay> current_;
    std::uint64_t serial_ = 0;
};

// "paper-delay2" of ".../paper-delay2.mcap" or of a folder ".../paper-delay2/".
std::string overlay_name(const std::string& path);

}  // namespace shoal
