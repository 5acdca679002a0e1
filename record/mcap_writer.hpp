// An MCAP writer (https://mcap.dev/spec), written from the specification: magic, header,
// schemas and channels in the data section, messages in zstd-compressed chunks each followed by
// its message indexes, data end with the data section's CRC, a summary (schemas, channels,
// statistics, chunk indexes, metadata indexes) with summary offsets, footer, magic.
// Each finished chunk is flushed to the file at once, so that a process killed mid-run leaves a
// file readable up to its last complete chunk (McapReader recovers it).
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "record/mcap_bytes.hpp"

namespace shoal::mcap {

struct Schema {
    std::uint16_t id = 0;
    std::string name, encoding, data;
};

struct Channel {
    std::uint16_t id = 0;
    std::uint16_t schema_id = 0;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
};

struct WriterOptions {
    std::string profile;  // empty: no well-known profile
    std::string library = "shoal";
    std::size_t chunk_size = 1u << 20;  // uncompressed bytes after which a chunk closes
    // 1, not zstd's default 3: on shoal's sample JSON level 1 compresses twice as fast and
    // smaller (the 800 s paper chunks, `zstd -b1 -B1M`: x4.00 at 225 MB/s; level 3: x3.61 at
    // 117 MB/s), and compression was the recorder's largest cost.
    int zstd_level = 1;
};

class Writer {
  public:
    // Creates (truncates) `path` and writes the magic and header. Throws FileRefused
    // (sim/io/file_rules.hpp) when `path` exists and is not a regular file (a device, a FIFO, a
    // folder, a symbolic link), std::runtime_error when it cannot be created.
    Writer(const std::string& path, WriterOptions options = {});
    ~Writer();  // closes the file as it is (no summary) unless close() ran: see close()
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    std::uint16_t add_schema(std::string name, std::string encoding, std::string data);
    std::uint16_t add_channel(std::uint16_t schema_id, std::string topic,
                              std::string message_encoding,
                              std::map<std::string, std::string> metadata = {});
    // Appends a message to the open chunk; the chunk is written once it reaches chunk_size.
    void write(std::uint16_t channel, std::uint64_t log_time, std::string_view data);
    // A Metadata record (outside chunks), indexed in the summary.
    void add_metadata(std::string name, std::map<std::string, std::string> values);
    // Writes the open chunk, if any, and flushes the file.
    void flush_chunk();
    std::size_t chunk_bytes() const { return chunk_.size(); }  // uncompressed, in the open chunk
    std::uint64_t file_bytes() const { return offset_; }
    std::uint64_t messages() const { return message_count_; }
    // Writes the last chunk, data end, the summary, summary offsets, footer and magic. A writer
    // destroyed without close() leaves the file as a crashed process would: readable up to its
    // last chunk.
    void close();

  private:
    struct ChunkIndex {
        std::uint64_t start = 0, end = 0, offset = 0, length = 0;
        std::map<std::uint16_t, std::uint64_t> index_offsets;
        std::uint64_t index_length = 0, compressed = 0, uncompressed = 0;
    };
    void emit(const std::string& bytes);  // to the file, counted in the data-section CRC
    void emit_record(Op op, const std::string& content);
    static std::string schema_content(const Schema& s);
    static std::string channel_content(const Channel& c);

    WriterOptions options_;
    std::FILE* file_ = nullptr;
    std::string path_;
    std::uint64_t offset_ = 0;
    std::uint32_t data_crc_ = 0;
    bool closed_ = false;

    std::vector<Schema> schemas_;
    std::vector<Channel> channels_;
    std::vector<ChunkIndex> chunk_indexes_;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> metadata_at_;  // offset, length
    std::vector<std::string> metadata_names_;

    ByteWriter chunk_;
    std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>>
        chunk_index_;  // time, offset

    std::uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
    std::map<std::uint16_t, std::uint64_t> channel_counts_;
    std::vector<std::uint32_t> sequence_;  // per channel
};

}  // namespace shoal::mcap
