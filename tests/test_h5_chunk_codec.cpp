// record/h5_chunk_codec: a chunk encoded as HDF5's shuffle + deflate pipeline decodes (zlib's
// inflate, then the unshuffle) to the same bits, whatever it chose per byte plane.
#include <gtest/gtest.h>
#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "record/h5_chunk_codec.hpp"

namespace shoal {
namespace {

// The reader's side: inflate unless deflate was skipped, then gather byte j of value i back
// from plane j.
std::vector<std::uint32_t> decode(const ChunkEncoder::Encoded& e, std::size_t n) {
    std::vector<unsigned char> shuffled(n * 4);
    if (e.filter_mask == 0) {
        uLongf size = uLongf(shuffled.size());
        EXPECT_EQ(uncompress(shuffled.data(), &size, e.bytes.data(), uLong(e.bytes.size())), Z_OK);
        EXPECT_EQ(size, shuffled.size());
    } else {
        EXPECT_EQ(e.filter_mask, 2u);  // deflate (filter 1) skipped, shuffle applied
        EXPECT_EQ(e.bytes.size(), shuffled.size());
        std::copy(e.bytes.begin(), e.bytes.end(), shuffled.begin());
    }
    std::vector<std::uint32_t> bits(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < 4; ++j)
            bits[i] |= std::uint32_t(shuffled[j * n + i]) << (8 * j);
    }
    return bits;
}

std::vector<std::uint32_t> bits_of(const std::vector<float>& v) {
    std::vector<std::uint32_t> b;
    for (const float x : v) b.push_back(std::bit_cast<std::uint32_t>(x));
    return b;
}

TEST(H5ChunkCodec, ByteEntropyOfKnownPlanes) {
    const std::vector<unsigned char> constant(1000, 7);
    EXPECT_DOUBLE_EQ(byte_entropy(constant), 0.0);
    std::vector<unsigned char> two(1000);
    for (std::size_t i = 0; i < two.size(); ++i) two[i] = i % 2 ? 3 : 200;
    EXPECT_DOUBLE_EQ(byte_entropy(two), 1.0);
    std::vector<unsigned char> all(256 * 40);
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<unsigned char>(i);
    EXPECT_DOUBLE_EQ(byte_entropy(all), 8.0);
}

TEST(H5ChunkCodec, MeasuredFloatsDecodeToTheSameBitsAndShrink) {
    // A trajectory's floats: smooth high bytes, noisy low mantissa bytes (stored planes), with
    // zeros, a NaN and an infinity among them.
    std::mt19937 random(3);
    std::normal_distribution<double> noise(0.0, 0.01);
    std::vector<float> v;
    for (int i = 0; i < 50000; ++i) v.push_back(float(60.0 * std::sin(0.001 * i) + noise(random)));
    v.insert(v.end(), 20000, 0.0f);
    v.push_back(std::nanf(""));
    v.push_back(INFINITY);
    ChunkEncoder encoder;
    const ChunkEncoder::Encoded e = encoder.encode(v);
    EXPECT_EQ(e.filter_mask, 0u);
    EXPECT_LT(e.bytes.size(), v.size() * 4 * 3 / 4);
    EXPECT_EQ(decode(e, v.size()), bits_of(v));
    // The encoder is reused chunk after chunk: a second, different chunk decodes too.
    std::vector<float> w(4096, 1.5f);
    const ChunkEncoder::Encoded e2 = encoder.encode(w);
    EXPECT_LT(e2.bytes.size(), 200u);
    EXPECT_EQ(decode(e2, w.size()), bits_of(w));
}

TEST(H5ChunkCodec, NoiseInEveryByteIsWrittenShuffledWithoutDeflate) {
    std::mt19937 random(5);
    std::vector<float> v;
    for (int i = 0; i < 30000; ++i) v.push_back(std::bit_cast<float>(std::uint32_t(random())));
    ChunkEncoder encoder;
    const ChunkEncoder::Encoded e = encoder.encode(v);
    EXPECT_EQ(e.filter_mask, 2u);
    EXPECT_EQ(decode(e, v.size()), bits_of(v));
}

}  // namespace
}  // namespace shoal
