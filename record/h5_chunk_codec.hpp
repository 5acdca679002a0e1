// One chunk of a float32 dataset encoded as HDF5's shuffle filter and then its deflate filter
// would encode it, written by H5Dwrite_chunk, so that any HDF5 reader (h5py, a notebook's)
// decodes it with the standard filters — but at a fraction of the compressor's time.
// After the shuffle a chunk is four byte planes (the least significant byte of every value,
// then the next, ...). The low planes of measured floats are mantissa noise, which deflate
// cannot shrink and spends most of its time on; a plane whose byte entropy is above
// kStoredEntropy is written as deflate's stored blocks (a copy), the others at level 1. It is
// still one zlib stream, as the deflate filter reads it.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <span>
#include <vector>

namespace shoal {

// Huffman coding saves at most (8 - H) / 8 of a plane of byte entropy H bits: 6 % above 7.5.
inline constexpr double kStoredEntropy = 7.5;

class ChunkEncoder {
  public:
    ChunkEncoder();
    ~ChunkEncoder();
    ChunkEncoder(const ChunkEncoder&) = delete;
    ChunkEncoder& operator=(const ChunkEncoder&) = delete;

    struct Encoded {
        std::span<const unsigned char> bytes;  // valid until the next encode
        std::uint32_t filter_mask;             // H5Dwrite_chunk's: bit 1 when deflate did not pay
    };
    // The chunk's values (the whole chunk, padded), for a pipeline of shuffle then deflate.
    Encoded encode(std::span<const float> values);

  private:
    z_stream z_{};
    std::vector<unsigned char> shuffled_, deflated_;
};

// The byte entropy of a plane in bits per byte (0..8).
double byte_entropy(std::span<const unsigned char> plane);

}  // namespace shoal
