// `shoal snapshot ... --compare GOLDEN.png`: the snapshot against a golden image, for anyone's
// CI (docs/console.md, "Snapshot tests in your CI"), with the comparison shoal's own golden tests
// use (ui/platform/image_compare.hpp).
#pragma once

#include <optional>
#include <string>

#include "ui/layout.hpp"
#include "ui/platform/image.hpp"

namespace shoal {

struct SnapshotCompare {
    std::string golden;           // the expected PNG
    double tolerance = 0;         // of 255, in one tile's mean of one channel
    int tile = 0;                 // px
    std::string diff;             // where the diff image goes (empty: only when it differs,
                                  // as GOLDEN-diff.png in the working directory)
    std::optional<PanelId> only;  // the snapshot is of this panel alone
    bool timeline = false;        // a recording's console: its timeline bar along the bottom
};

// Prints the verdict (and, when it differs, the worst tile and the panels whose pixels differ);
// kExitOk within the tolerance, kExitImageDiffers outside it or for images of different sizes.
// Throws std::runtime_error for a golden image that cannot be read.
int compare_snapshot(const Image& actual, const SnapshotCompare& c);

}  // namespace shoal
