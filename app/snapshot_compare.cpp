#include "app/snapshot_compare.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <vector>

#include "app/exit_codes.hpp"
#include "sim/mission/number_text.hpp"
#include "ui/platform/image_compare.hpp"
#include "ui/timeline_bar.hpp"

namespace shoal {

namespace {

// What the console drew over the tile at (x, y): the panels of the windows it overlaps (a
// tabbed window shows its first tab in a snapshot), and the timeline bar of a recording.
std::vector<std::string> regions_of(const SnapshotCompare& c, int x, int y, ImVec2 size) {
    if (c.only) return {panel_info(*c.only).name};
    const float x0 = float(x), y0 = float(y), x1 = x0 + float(c.tile), y1 = y0 + float(c.tile);
    std::vector<std::string> out;
    ImVec2 display = size;
    if (c.timeline) {
        display.y -= kTimelineHeight;
        if (y1 > display.y) out.emplace_back("timeline bar");
    }
    for (const WindowInfo& w : windows()) {
        const Rect r = window_rect(w.id, display);
        if (x0 < r.max.x && x1 > r.min.x && y0 < r.max.y && y1 > r.min.y) {
            out.emplace_back(panel_info(w.panels[0]).name);
        }
    }
    return out;
}

std::string default_diff_path(const std::string& golden) {
    return std::filesystem::path(golden).stem().string() + "-diff.png";
}

}  // namespace

int compare_snapshot(const Image& actual, const SnapshotCompare& c) {
    const Image golden = read_png(c.golden);
    if (golden.width != actual.width || golden.height != actual.height) {
        std::printf("differs: %s is %dx%d, the snapshot %dx%d (give --size %dx%d)\n",
                    c.golden.c_str(), golden.width, golden.height, actual.width, actual.height,
                    golden.width, golden.height);
        return kExitImageDiffers;
    }
    const ImageComparison r = compare_images(actual, golden, c.tile, c.tolerance);
    const bool same = r.over.empty();
    const std::string diff = c.diff.empty() && !same ? default_diff_path(c.golden) : c.diff;
    if (!diff.empty()) write_png(r.diff, diff);
    const std::string worst = format_number(std::round(r.worst.worst * 100) / 100);
    if (same) {
        std::printf("matches %s: every %d px tile within %s (worst %s, at %d, %d)%s%s\n",
                    c.golden.c_str(), c.tile, format_number(c.tolerance).c_str(), worst.c_str(),
                    r.worst.x, r.worst.y, diff.empty() ? "" : "; diff ", diff.c_str());
        return kExitOk;
    }
    std::vector<std::string> regions;
    std::set<std::string> seen;
    for (const TileDifference& t : r.over) {
        const ImVec2 size(float(actual.width), float(actual.height));
        for (const std::string& name : regions_of(c, t.x, t.y, size)) {
            if (seen.insert(name).second) regions.push_back(name);
        }
    }
    std::string names;
    for (const std::string& n : regions) names += (names.empty() ? "" : ", ") + n;
    std::printf(
        "differs from %s: %zu of %d px tiles beyond %s (worst %s at %d, %d); panels: %s; diff "
        "%s\n",
        c.golden.c_str(), r.over.size(), c.tile, format_number(c.tolerance).c_str(), worst.c_str(),
        r.worst.x, r.worst.y, names.c_str(), std::filesystem::absolute(diff).string().c_str());
    return kExitImageDiffers;
}

}  // namespace shoal
