// Two console images compared tile by tile, for shoal's golden-image tests
// (tests/support/golden.hpp) and for anyone's CI (`shoal snapshot --compare`, docs/console.md
// "Snapshot tests in your CI"): the one comparison, with its tolerance, and a diff image.
#pragma once

#include <string>
#include <vector>

#include "ui/platform/image.hpp"

namespace shoal {

// Per-tile mean colour, compared channel by channel: a glyph or a line moved by a pixel barely
// changes a tile's mean, a missing panel or an empty plot changes it by far more.
struct TileDifference {
    double worst = 0;  // of 255: the largest difference of one channel's mean over a tile
    int x = 0, y = 0;  // that tile's top-left pixel
};

inline constexpr int kDefaultTile = 20;            // px
inline constexpr double kDefaultTolerance = 10.0;  // of 255, in one tile's mean of one channel

// The worst tile of two images of the same size.
TileDifference compare_tiles(const Image& a, const Image& b, int tile);

struct ImageComparison {
    TileDifference worst;
    std::vector<TileDifference> over;  // every tile beyond the tolerance, row by row
    // The expected image dimmed to grey, every pixel that differs at all in magenta (brighter
    // for a larger difference), and each tile beyond the tolerance framed in red.
    Image diff;
};

// `actual` against `expected` (the same size: check before).
ImageComparison compare_images(const Image& actual, const Image& expected, int tile,
                               double tolerance);

}  // namespace shoal
