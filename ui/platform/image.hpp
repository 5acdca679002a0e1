// RGBA images of the console and their PNG files (stb_image / stb_image_write from Debian's
// libstb, the library Debian's imgui already links).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace shoal {

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;  // width x height x 4, top row first

    const std::uint8_t* pixel(int x, int y) const {
        return &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
    }
};

// Writes atomically (temporary file beside it, then rename), so a reader never sees half a PNG.
// Throws std::runtime_error when the file cannot be written.
void write_png(const Image& image, const std::string& path);
// Throws std::runtime_error when the file is missing or not an image.
Image read_png(const std::string& path);

}  // namespace shoal
