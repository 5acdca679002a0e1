#include "ui/platform/image.hpp"

#include <stb_image.h>
#include <stb_image_write.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "sim/io/file_rules.hpp"

namespace shoal {

void write_png(const Image& image, const std::string& path) {
    std::vector<char> png;
    const auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<char>*>(context);
        out->insert(out->end(), static_cast<char*>(data), static_cast<char*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &png, image.width, image.height, 4, image.rgba.data(),
                                image.width * 4)) {
        throw std::runtime_error("cannot encode " + path + " as PNG");
    }
    check_write_target(path);
    const std::filesystem::path target(path);
    std::filesystem::path temporary = target;
    temporary += ".tmp";
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out.write(png.data(), static_cast<std::streamsize>(png.size()));
        if (!out) throw std::runtime_error("cannot write " + temporary.string());
    }
    std::error_code error;
    std::filesystem::rename(temporary, target, error);
    if (error) {
        std::filesystem::remove(temporary);
        throw std::runtime_error("cannot write " + path + ": " + error.message());
    }
}

Image read_png(const std::string& path) {
    int width = 0, height = 0, channels = 0;
    const std::unique_ptr<unsigned char, decltype(&stbi_image_free)> data(
        stbi_load(path.c_str(), &width, &height, &channels, 4), &stbi_image_free);
    if (!data) throw std::runtime_error("cannot read " + path + ": " + stbi_failure_reason());
    Image image{width, height, {}};
    image.rgba.assign(data.get(), data.get() + static_cast<std::size_t>(width) * height * 4);
    return image;
}

}  // namespace shoal
