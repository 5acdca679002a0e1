#include "record/recording_overlay.hpp"

#include <exception>
#include <memory>

#include "record/recording.hpp"
#include "sim/engine/model.hpp"

namespace shoal {

RunOverlay read_recording_overlay(const std::string& path, std::string name) {
    std::unique_ptr<Recording> rec;
    try {
        rec = std::make_unique<Recording>(path);
    } catch (const std::exception& e) {
        throw OverlayRefused(std::string("not a shoal recording: ") + e.what());
    }
    const auto& missions = rec->missions();
    if (rec->size() == 0 || missions.empty()) throw OverlayRefused(path + ": holds no samples");
    std::vector<std::string> vehicles;
    for (const auto& f : missions.front().mission.vehicles.followers) vehicles.push_back(f.name);
    OverlayBuilder builder(std::move(name), path, vehicles);
    std::size_t mission = 0;
    Mat5X offsets = make_model(missions.front().mission)->offsets;
    bool open = true;
    try {
        rec->samples(0, rec->size(), [&](std::size_t, const recording::Sample& s) {
            if (!open) return;
            while (mission + 1 < missions.size() && missions[mission + 1].log_time <= s.log_time) {
                ++mission;
                offsets = make_model(missions[mission].mission)->offsets;
            }
            if (s.names != vehicles) {
                builder.note("the fleet changed at t = " + std::to_string(s.record.t) +
                             " s (a new mission): shown up to there");
                open = false;
                return;
            }
            open = builder.add(history_row(s.record, offsets));
        });
    } catch (const OverlayRefused&) {
        throw;
    } catch (const std::exception& e) {
        throw OverlayRefused(path + ": " + e.what());
    }
    if (rec->recovery()) builder.note("the recording was cut short: " + rec->recovery()->reason);
    return builder.finish();
}

}  // namespace shoal
