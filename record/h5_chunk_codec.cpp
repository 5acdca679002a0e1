#include "record/h5_chunk_codec.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace shoal {

namespace {

constexpr std::size_t kPlanes = sizeof(float);
static_assert(kPlanes == 4 && std::numeric_limits<float>::is_iec559, "float32 datasets");

// The dataset's filter pipeline (record/h5_results.cpp): shuffle is filter 0, deflate filter 1.
constexpr std::uint32_t kDeflateSkipped = 1u << 1;

}  // namespace

double byte_entropy(std::span<const unsigned char> plane) {
    if (plane.empty()) return 0.0;
    std::array<std::size_t, 256> count{};
    for (const unsigned char b : plane) ++count[b];
    const double n = double(plane.size());
    double h = 0.0;
    for (const std::size_t c : count) {
        if (c != 0) h -= double(c) / n * std::log2(double(c) / n);
    }
    return h;
}

ChunkEncoder::ChunkEncoder() {
    if (deflateInit(&z_, 1) != Z_OK) throw std::runtime_error("zlib: deflateInit failed");
}

ChunkEncoder::~ChunkEncoder() {
    deflateEnd(&z_);
}

ChunkEncoder::Encoded ChunkEncoder::encode(std::span<const float> values) {
    // HDF5's shuffle of a little-endian float32 dataset: plane j holds byte j (from the least
    // significant) of every value. Taken from the value's bits, so on any host.
    const std::size_t n = values.size();
    shuffled_.resize(n * kPlanes);
    for (std::size_t i = 0; i < n; ++i) {
        const auto bits = std::bit_cast<std::uint32_t>(values[i]);
        for (std::size_t j = 0; j < kPlanes; ++j) {
            shuffled_[j * n + i] = static_cast<unsigned char>(bits >> (8 * j));
        }
    }
    // Room for every plane stored (5 bytes a 64 KiB block), the flushes between planes, the
    // zlib header and its checksum.
    deflated_.resize(compressBound(uLong(shuffled_.size())) + 64 * kPlanes);
    if (deflateReset(&z_) != Z_OK) throw std::runtime_error("zlib: deflateReset failed");
    z_.next_out = deflated_.data();
    z_.avail_out = uInt(deflated_.size());
    for (std::size_t j = 0; j < kPlanes; ++j) {
        const std::span<const unsigned char> plane(shuffled_.data() + j * n, n);
        const int level = byte_entropy(plane) > kStoredEntropy ? 0 : 1;
        if (deflateParams(&z_, level, Z_DEFAULT_STRATEGY) != Z_OK) {
            throw std::runtime_error("zlib: deflateParams failed");
        }
        z_.next_in = const_cast<unsigned char*>(plane.data());  // zlib's API is not const
        z_.avail_in = uInt(plane.size());
        const int flush = j + 1 == kPlanes ? Z_FINISH : Z_NO_FLUSH;
        const int status = deflate(&z_, flush);
        if (status != (flush == Z_FINISH ? Z_STREAM_END : Z_OK) || z_.avail_in != 0) {
            throw std::runtime_error("zlib: deflate failed");
        }
    }
    const std::size_t size = deflated_.size() - z_.avail_out;
    if (size >= shuffled_.size()) return {shuffled_, kDeflateSkipped};
    return {std::span<const unsigned char>(deflated_.data(), size), 0};
}

}  // namespace shoal
