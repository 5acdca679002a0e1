// Golden-image comparison shared by the console tests (tests/test_console.cpp) and the browser
// tests (tests/browser/): images live in tests/golden/NAME.png and change only on request,
// SHOAL_UPDATE_GOLDEN=1 (scripts/update-golden.sh).
#pragma once

#include <string>

#include "ui/platform/image_compare.hpp"

namespace shoal {

// The comparison is shoal snapshot --compare's (ui/platform/image_compare.hpp), with its
// default tile and tolerance.
inline constexpr int kGoldenTile = kDefaultTile;
inline constexpr double kGoldenTolerance = kDefaultTolerance;

// True when SHOAL_UPDATE_GOLDEN=1: golden images are written, not compared.
bool update_golden();

// Against tests/golden/NAME.png (every kGoldenTile tile within kGoldenTolerance), or, with
// SHOAL_UPDATE_GOLDEN=1, writes it and skips the test. A mismatch writes NAME-actual.png in the
// working directory and fails the test without stopping it.
void expect_matches_golden(const Image& image, const std::string& name);

}  // namespace shoal
