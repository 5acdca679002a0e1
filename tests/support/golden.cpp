#include "tests/support/golden.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace shoal {

bool update_golden() {
    const char* v = std::getenv("SHOAL_UPDATE_GOLDEN");
    return v && std::string(v) == "1";
}

void expect_matches_golden(const Image& image, const std::string& name) {
    const std::string path = SHOAL_SOURCE_DIR "/tests/golden/" + name + ".png";
    if (update_golden()) {
        write_png(image, path);
        GTEST_SKIP() << "golden image written: " << path;
    }
    ASSERT_TRUE(std::filesystem::exists(path))
        << path << " is missing; SHOAL_UPDATE_GOLDEN=1 writes it";
    const Image golden = read_png(path);
    ASSERT_EQ(golden.width, image.width);
    ASSERT_EQ(golden.height, image.height);
    const TileDifference d = compare_tiles(image, golden, kGoldenTile);
    if (d.worst > kGoldenTolerance) {
        const std::string actual = std::filesystem::absolute(name + "-actual.png").string();
        write_png(image, actual);
        ADD_FAILURE() << name << ": the " << kGoldenTile << " px tile at (" << d.x << ", " << d.y
                      << ") differs by " << d.worst << " > " << kGoldenTolerance
                      << " from the golden image; got " << actual;
    }
}

}  // namespace shoal
