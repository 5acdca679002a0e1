#include "ui/platform/image_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace shoal {

namespace {

// The largest per-channel difference of the tile's means at (tx, ty).
double tile_difference(const Image& a, const Image& b, int tx, int ty, int tile) {
    double sum_a[3] = {}, sum_b[3] = {};
    int count = 0;
    for (int y = ty; y < std::min(ty + tile, a.height); ++y) {
        for (int x = tx; x < std::min(tx + tile, a.width); ++x) {
            for (int c = 0; c < 3; ++c) sum_a[c] += a.pixel(x, y)[c], sum_b[c] += b.pixel(x, y)[c];
            ++count;
        }
    }
    double worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(sum_a[c] - sum_b[c]) / count);
    return worst;
}

void set(Image& image, int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    std::uint8_t* p = &image.rgba[(static_cast<std::size_t>(y) * image.width + x) * 4];
    p[0] = r, p[1] = g, p[2] = b, p[3] = 255;
}

}  // namespace

TileDifference compare_tiles(const Image& a, const Image& b, int tile) {
    TileDifference d;
    for (int ty = 0; ty < a.height; ty += tile) {
        for (int tx = 0; tx < a.width; tx += tile) {
            const double diff = tile_difference(a, b, tx, ty, tile);
            if (diff > d.worst) d = {diff, tx, ty};
        }
    }
    return d;
}

ImageComparison compare_images(const Image& actual, const Image& expected, int tile,
                               double tolerance) {
    ImageComparison out;
    Image& diff = out.diff;
    diff.width = expected.width;
    diff.height = expected.height;
    diff.rgba.assign(expected.rgba.size(), 255);
    for (int y = 0; y < expected.height; ++y) {
        for (int x = 0; x < expected.width; ++x) {
            const std::uint8_t *e = expected.pixel(x, y), *a = actual.pixel(x, y);
            int most = 0;
            for (int c = 0; c < 3; ++c) most = std::max(most, std::abs(int(e[c]) - int(a[c])));
            if (most > 0) {
                const int level = std::min(255, 96 + most);
                set(diff, x, y, std::uint8_t(level), 0, std::uint8_t(level));
            } else {
                const auto grey = std::uint8_t((e[0] * 77 + e[1] * 150 + e[2] * 29) / 256 / 3);
                set(diff, x, y, grey, grey, grey);
            }
        }
    }
    for (int ty = 0; ty < expected.height; ty += tile) {
        for (int tx = 0; tx < expected.width; tx += tile) {
            const double d = tile_difference(actual, expected, tx, ty, tile);
            if (d > out.worst.worst) out.worst = {d, tx, ty};
            if (d <= tolerance) continue;
            out.over.push_back({d, tx, ty});
            const int x1 = std::min(tx + tile, expected.width) - 1;
            const int y1 = std::min(ty + tile, expected.height) - 1;
            for (int x = tx; x <= x1; ++x) set(diff, x, ty, 255, 0, 0), set(diff, x, y1, 255, 0, 0);
            for (int y = ty; y <= y1; ++y) set(diff, tx, y, 255, 0, 0), set(diff, x1, y, 255, 0, 0);
        }
    }
    return out;
}

}  // namespace shoal
