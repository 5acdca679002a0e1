// Golden-image comparison shared by the console tests (tests/test_console.cpp) and the browser
// tests (tests/browser/): images live in tests/golden/NAME.png and change only on request,
// SHOAL_UPDATE_GOLDEN=1 (scripts/update-golden.sh).
#pragma once

#include <string>

#include "ui/platform/image.hpp"

namespace shoal {

// Per-tile mean colour, compared channel by channel: a glyph or a line moved by a pixel barely
// changes a tile's mean, a missing panel or an empty plot changes it by far more.
struct TileDifference {
    double worst = 0;
    int x = 0, y = 0;  // the worst tile's top-left pixel
};

TileDifference compare_tiles(const Image& a, const Image& b, int tile);

inline constexpr int kGoldenTile = 20;            // px
inline constexpr double kGoldenTolerance = 10.0;  // of 255, in one tile's mean of one channel

// True when SHOAL_UPDATE_GOLDEN=1: golden images are written, not compared.
bool update_golden();

// Against tests/golden/NAME.png (every kGoldenTile tile within kGoldenTolerance), or, with
// SHOAL_UPDATE_GOLDEN=1, writes it and skips the test. A mismatch writes NAME-actual.png in the
// working directory and fails the test without stopping it.
void expect_matches_golden(const Image& image, const std::string& name);

}  // namespace shoal
