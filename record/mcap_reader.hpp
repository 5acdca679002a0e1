// An MCAP reader (https://mcap.dev/spec), written from the specification. It maps the file
// and finds the chunks from the summary (footer -> summary -> chunk indexes), so that opening
// and seeking cost the same for any length; a file without a valid summary (a writer killed
// mid-run) is read by scanning its data section up to the last complete record instead, and
// says what was lost. verify() checks everything a file claims: CRCs, indexes, statistics.
// It reads only a regular file of at most kMaxRecordingBytes (sim/io/file_rules.hpp), and a
// chunk's sizes are the file's word: no chunk is inflated beyond what its compressed size can
// plausibly hold (max_chunk_bytes), checked before anything is allocated.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "record/mcap_bytes.hpp"
#include "record/mcap_writer.hpp"

namespace shoal::mcap {

// The most a chunk may inflate to: kMaxChunkRatio times its compressed size, plus
// kChunkSlackBytes (the writer's chunk size, so that any chunk it closes at that size opens
// whatever its ratio), and never more than kMaxChunkBytes. shoal's chunks inflate x4 (the 800 s
// paper run), x42 at most (fleet-10000's first chunk: its mission and first sample), and a
// sample of 10 000 followers all at zero x161 (zstd level 1; x187 at level 19).
inline constexpr std::uint64_t kMaxChunkRatio = 256;
inline constexpr std::uint64_t kChunkSlackBytes = std::uint64_t(1) << 20;
inline constexpr std::uint64_t kMaxChunkBytes = std::uint64_t(1) << 30;
constexpr std::uint64_t max_chunk_bytes(std::uint64_t compressed) {
    return compressed > (kMaxChunkBytes - kChunkSlackBytes) / kMaxChunkRatio
               ? kMaxChunkBytes
               : compressed * kMaxChunkRatio + kChunkSlackBytes;
}

struct ChunkInfo {
    std::uint64_t start_time = 0, end_time = 0;
    std::uint64_t offset = 0, length = 0;  // the chunk record, opcode and length included
    std::uint64_t compressed = 0, uncompressed = 0;
    std::string compression;
    std::map<std::uint16_t, std::uint64_t> index_offsets;  // channel -> message index record
    std::uint64_t index_length = 0;
};

struct Statistics {
    std::uint64_t messages = 0;
    std::uint16_t schemas = 0;
    std::uint32_t channels = 0, attachments = 0, metadata = 0, chunks = 0;
    std::uint64_t start_time = 0, end_time = 0;
    std::map<std::uint16_t, std::uint64_t> channel_messages;
};

struct MessageView {
    std::uint16_t channel = 0;
    std::uint32_t sequence = 0;
    std::uint64_t log_time = 0, publish_time = 0;
    std::string_view data;  // valid while the chunk it came from is (see Reader::messages)
};

// What a file without a valid footer and summary still holds.
struct Recovery {
    std::uint64_t file_bytes = 0;
    std::uint64_t readable_bytes = 0;  // up to the end of the last complete record
    std::string reason;                // why the summary could not be used
    // Empty when the file is only cut short (its data section ends in a record that does not
    // fit: a writer that did not finish). Otherwise the first damage found: a summary that
    // fails its CRC or does not parse, or the record (a chunk that fails its CRC, ...) at which
    // the scan stopped before the end.
    std::string damage;
};

class Reader {
  public:
    // Maps `path`. Throws FileRefused (a std::runtime_error, sim/io/file_rules.hpp) if it is not
    // a regular file of at most kMaxRecordingBytes or cannot be read, FormatError if it is not
    // an MCAP file at all (no leading magic and header).
    explicit Reader(const std::string& path);
    ~Reader();
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;

    const std::vector<Schema>& schemas() const { return schemas_; }
    const std::vector<Channel>& channels() const { return channels_; }
    const std::vector<ChunkInfo>& chunks() const { return chunks_; }  // in file order
    const std::optional<Statistics>& statistics() const { return statistics_; }
    const std::map<std::string, std::map<std::string, std::string>>& metadata() const {
        return metadata_;
    }
    const std::optional<Recovery>& recovery() const {
        return recovery_;
    }  // set when the summary was unusable
    std::string_view library() const { return library_; }
    std::string_view bytes() const { return file(); }  // the whole mapped file
    const Channel* channel(std::string_view topic) const;

    // The chunk's records, decompressed and CRC-checked. Throws FormatError otherwise, naming
    // the file and the chunk's offset ("PATH: chunk at byte N: CRC mismatch ...").
    std::string chunk_records(const ChunkInfo& chunk) const;
    // Calls `each` for every message of the chunk, in file order.
    void messages(const ChunkInfo& chunk,
                  const std::function<void(const MessageView&)>& each) const;
    // Every message of the file, chunk by chunk.
    void messages(const std::function<void(const MessageView&)>& each) const;
    // The first chunk whose messages may reach `log_time` (end_time >= log_time), by binary
    // search over the chunk index: chunks().size() when none.
    std::size_t chunk_at(std::uint64_t log_time) const;

    // Checks the whole file: magic, header, every record's framing, data-section CRC, each
    // chunk's CRC and sizes, chunk indexes against the chunks, message indexes against the
    // messages, statistics against the counts, schemas and channels against their copies.
    // Throws FormatError naming the first inconsistency and where it lies ("chunk 14 of 16 (at
    // byte N, log time 650 to 699.5 s): CRC mismatch ..."); returns the number of messages.
    std::uint64_t verify() const;

  private:
    void read_structure();  // the header, then the summary or a scan of the data section
    bool read_summary();    // false: the footer says the file has none
    void scan_data_section(std::string reason, std::string damage);
    // The chunk's records into `out`, decompressed and CRC-checked: "" or why not.
    std::string inflate(const ChunkInfo& chunk, std::string& out) const;
    void add_schema(Schema s);
    void add_channel(Channel c);

    std::string path_;
    const char* data_ = nullptr;
    std::size_t size_ = 0;
    std::string_view file() const { return {data_, size_}; }

    std::string library_;
    std::vector<Schema> schemas_;
    std::vector<Channel> channels_;
    std::vector<ChunkInfo> chunks_;
    std::optional<Statistics> statistics_;
    std::map<std::string, std::map<std::string, std::string>> metadata_;
    std::optional<Recovery> recovery_;
    std::uint64_t data_start_ = 0;  // first record after the header
};

// Record parsers shared by the reader's summary and data-section paths.
Schema parse_schema(std::string_view content, std::uint64_t at);
MessageView parse_message(std::string_view content, std::uint64_t at);
Channel parse_channel(std::string_view content, std::uint64_t at);
ChunkInfo parse_chunk_header(std::string_view content, std::uint64_t at,
                             std::uint64_t record_length);

}  // namespace shoal::mcap
