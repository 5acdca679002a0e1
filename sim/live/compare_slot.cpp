#include "sim/live/compare_slot.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>

namespace shoal {

namespace {

std::string listed(const std::vector<std::string>& names) {
    std::string out;
    for (std::size_t k = 0; k < names.size() && k < 8; ++k) out += (k ? ", " : "") + names[k];
    if (names.size() > 8) out += ", ... (" + std::to_string(names.size()) + ")";
    return out;
}

}  // namespace

std::string overlay_name(const std::string& path) {
    std::filesystem::path p(path);
    if (p.filename().empty()) p = p.parent_path();  // "run/"
    return p.extension() == ".mcap" ? p.stem().string() : p.filename().string();
}

CompareSlot::CompareSlot(RecordingReader recording, std::optional<MissionsFolder> folder)
    : recording_(std::move(recording)), folder_(std::move(folder)) {}

std::shared_ptr<const RunOverlay> CompareSlot::read(const std::string& path,
                                                    const std::string& shown,
                                                    const std::vector<std::string>& fleet) const {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        throw OverlayRefused("run " + shown + ": there is no such file or folder", "not_found");
    RunOverlay o;
    if (S_ISDIR(st.st_mode)) {
        o = read_results_overlay(path, overlay_name(path));
    } else if (S_ISREG(st.st_mode) && path.ends_with(".mcap") && recording_) {
        o = recording_(path, overlay_name(path));
    } else {
        throw OverlayRefused("run " + shown +
                             ": neither a recording (NAME.mcap) nor a `shoal run --out` folder");
    }
    o.source = shown;
    std::vector<std::string> missing, extra;
    for (const auto& name : fleet) {
        if (std::find(o.vehicles.begin(), o.vehicles.end(), name) == o.vehicles.end())
            missing.push_back(name);
    }
    for (const auto& name : o.vehicles) {
        if (std::find(fleet.begin(), fleet.end(), name) == fleet.end()) extra.push_back(name);
    }
    if (extra.size() == o.vehicles.size())
        throw OverlayRefused("run " + shown + ": none of its followers (" + listed(o.vehicles) +
                                 ") is in this run (" + listed(fleet) +
                                 "); vehicles are matched by name",
                             "no_vehicle_in_common");
    if (!missing.empty()) o.notes.push_back("not in " + o.name + ": " + listed(missing));
    if (!extra.empty()) o.notes.push_back("not in this run, not shown: " + listed(extra));
    return std::make_shared<const RunOverlay>(std::move(o));
}

std::shared_ptr<const RunOverlay> CompareSlot::load(const std::string& run,
                                                    const std::vector<std::string>& fleet) {
    if (!folder_) return load_path(run, fleet);
    std::string path;
    try {
        path = folder_->run_path(run);
    } catch (const FileRefused& e) {
        throw OverlayRefused(e.what(), "forbidden_path");
    }
    auto overlay = read(path, run, fleet);
    show(overlay);
    return overlay;
}

std::shared_ptr<const RunOverlay> CompareSlot::load_path(const std::string& path,
                                                         const std::vector<std::string>& fleet) {
    auto overlay = read(path, path, fleet);
    show(overlay);
    return overlay;
}

void CompareSlot::show(std::shared_ptr<const RunOverlay> overlay) {
    const std::lock_guard lock(mutex_);
    current_ = std::move(overlay);
    ++serial_;
}

void CompareSlot::clear() {
    show(nullptr);
}

std::shared_ptr<const RunOverlay> CompareSlot::current() const {
    const std::lock_guard lock(mutex_);
    return current_;
}

std::uint64_t CompareSlot::serial() const {
    const std::lock_guard lock(mutex_);
    return serial_;
}

}  // namespace shoal
