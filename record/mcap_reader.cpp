#include "record/mcap_reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>
#include <stdexcept>

#include "sim/io/file_rules.hpp"

namespace shoal::mcap {

namespace {

constexpr std::uint64_t kRecordHead = 9;  // opcode + length
constexpr std::uint64_t kFooterRecord = 9 + 20;

std::string at_text(std::uint64_t at) {
    return " at byte " + std::to_string(at);
}

std::string hex32(std::uint32_t v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%08x", v);
    return buf;
}

// Log times (ns) in seconds, as a chunk's messages span them.
std::string seconds_text(std::uint64_t ns) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(ns) * 1e-9);
    return buf;
}

// One framed record of a section: opcode, content, where it starts.
struct Record {
    Op op;
    std::string_view content;
    std::uint64_t offset = 0;  // of the opcode
    std::uint64_t end = 0;     // one past the content
};

// The next record at `pos` of `data` (base: `data`'s offset in the file), or nothing if the
// record does not fit: the caller decides whether that is the end or damage.
std::optional<Record> next_record(std::string_view data, std::uint64_t pos,
                                  std::uint64_t base = 0) {
    if (data.size() < kRecordHead || pos > data.size() - kRecordHead) return std::nullopt;
    ByteReader r(data.substr(pos, kRecordHead), "record");
    const auto op = static_cast<Op>(r.u8());
    const std::uint64_t length = r.u64();
    if (length > data.size() - pos - kRecordHead) return std::nullopt;
    return Record{op, data.substr(pos + kRecordHead, length), base + pos,
                  base + pos + kRecordHead + length};
}

Statistics parse_statistics(std::string_view content, std::uint64_t at) {
    ByteReader r(content, "statistics", at);
    Statistics s;
    s.messages = r.u64();
    s.schemas = r.u16();
    s.channels = r.u32();
    s.attachments = r.u32();
    s.metadata = r.u32();
    s.chunks = r.u32();
    s.start_time = r.u64();
    s.end_time = r.u64();
    s.channel_messages = r.id_map();
    return s;
}

ChunkInfo parse_chunk_index(std::string_view content, std::uint64_t at) {
    ByteReader r(content, "chunk index", at);
    ChunkInfo c;
    c.start_time = r.u64();
    c.end_time = r.u64();
    c.offset = r.u64();
    c.length = r.u64();
    c.index_offsets = r.id_map();
    c.index_length = r.u64();
    c.compression = r.str();
    c.compressed = r.u64();
    c.uncompressed = r.u64();
    return c;
}

bool same(const Schema& a, const Schema& b) {
    return a.id == b.id && a.name == b.name && a.encoding == b.encoding && a.data == b.data;
}
bool same(const Channel& a, const Channel& b) {
    return a.id == b.id && a.schema_id == b.schema_id && a.topic == b.topic &&
           a.message_encoding == b.message_encoding && a.metadata == b.metadata;
}

[[noreturn]] void bad(const std::string& what) {
    throw FormatError(what);
}

}  // namespace

MessageView parse_message(std::string_view content, std::uint64_t at) {
    ByteReader r(content, "message", at);
    MessageView m;
    m.channel = r.u16();
    m.sequence = r.u32();
    m.log_time = r.u64();
    m.publish_time = r.u64();
    m.data = r.rest();
    return m;
}

Schema parse_schema(std::string_view content, std::uint64_t at) {
    ByteReader r(content, "schema", at);
    Schema s;
    s.id = r.u16();
    s.name = r.str();
    s.encoding = r.str();
    s.data = std::string(r.raw(r.u32()));
    return s;
}

Channel parse_channel(std::string_view content, std::uint64_t at) {
    ByteReader r(content, "channel", at);
    Channel c;
    c.id = r.u16();
    c.schema_id = r.u16();
    c.topic = r.str();
    c.message_encoding = r.str();
    c.metadata = r.string_map();
    return c;
}

ChunkInfo parse_chunk_header(std::string_view content, std::uint64_t at,
                             std::uint64_t record_length) {
    ByteReader r(content, "chunk", at);
    ChunkInfo c;
    c.start_time = r.u64();
    c.end_time = r.u64();
    c.uncompressed = r.u64();
    r.u32();  // crc: checked when the chunk is read
    c.compression = r.str();
    c.compressed = r.u64();
    if (c.compressed != r.left())
        r.fail("records length " + std::to_string(c.compressed) + " != the rest of the chunk");
    c.offset = at - kRecordHead;
    c.length = record_length;
    return c;
}

Reader::Reader(const std::string& path) : path_(path) {
    // A regular file within the limit, refused with file_rules' reasons ("recording PATH: cannot
    // open: it is a character device, not a regular file"): a device would map as an empty or an
    // endless file, a FIFO would block the open.
    regular_file_size(path, kMaxRecordingBytes, "recording");
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) throw FileRefused("recording " + path + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        const std::string why = std::strerror(errno);
        ::close(fd);
        throw FileRefused("recording " + path + ": cannot read: " + why);
    }
    // What is mapped is what was checked, though the name may have been replaced in between.
    if (!S_ISREG(st.st_mode) || static_cast<std::uint64_t>(st.st_size) > kMaxRecordingBytes) {
        ::close(fd);
        throw FileRefused("recording " + path +
                          ": replaced while being opened by something other than a regular file "
                          "of at most " +
                          std::to_string(kMaxRecordingBytes) + " bytes");
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0) {
        void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
        if (p == MAP_FAILED) {
            ::close(fd);
            throw std::runtime_error("cannot map " + path + ": " + std::strerror(errno));
        }
        data_ = static_cast<const char*>(p);
    }
    ::close(fd);
    try {
        read_structure();
    } catch (...) {
        // No destructor runs for a constructor that throws: without this, every refused file
        // kept its mapping (a fuzz run ran out of mappings after 361 623 inputs).
        if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
        data_ = nullptr;
        throw;
    }
}

void Reader::read_structure() {
    const std::string& path = path_;
    if (size_ < sizeof kMagic || std::memcmp(data_, kMagic, sizeof kMagic) != 0) {
        throw FormatError(path + " is not an MCAP file (no MCAP magic at its start)");
    }
    const auto header = next_record(file(), sizeof kMagic);
    if (!header || header->op != Op::header)
        throw FormatError(path + ": no MCAP header record after the magic");
    ByteReader h(header->content, "header", header->offset);
    h.str();  // profile
    library_ = h.str();
    data_start_ = header->end;

    // The footer and summary, when whole; else the data section as far as it goes.
    const std::uint64_t tail = sizeof kMagic + kFooterRecord;
    if (size_ < data_start_ + tail ||
        std::memcmp(data_ + size_ - sizeof kMagic, kMagic, sizeof kMagic) != 0) {
        scan_data_section("no footer and closing magic (the writer did not finish)", "");
        return;
    }
    try {
        if (!read_summary())
            scan_data_section("the footer points to no summary (written without one)", "");
    } catch (const FormatError& e) {
        schemas_.clear();
        channels_.clear();
        chunks_.clear();
        statistics_.reset();
        metadata_.clear();
        // A writer that finished wrote its summary: one that does not read is damage.
        const std::string why = std::string("unusable summary: ") + e.what();
        scan_data_section(why, why);
    }
}

Reader::~Reader() {
    if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
}

bool Reader::read_summary() {
    const std::uint64_t footer_at = size_ - sizeof kMagic - kFooterRecord;
    ByteReader f(file().substr(footer_at, kFooterRecord), "footer", footer_at);
    if (static_cast<Op>(f.u8()) != Op::footer || f.u64() != 20) f.fail("not a footer record");
    const std::uint64_t summary_start = f.u64();
    const std::uint64_t offsets_start = f.u64();
    const std::uint32_t crc = f.u32();
    if (summary_start == 0) return false;
    if (summary_start < data_start_ || summary_start > footer_at)
        f.fail("summary start out of the file");
    if (offsets_start != 0 && (offsets_start < summary_start || offsets_start > footer_at)) {
        f.fail("summary offset start out of the file");
    }
    if (crc != 0) {
        const std::uint32_t actual =
            crc32(file().substr(summary_start, footer_at + kFooterRecord - 4 - summary_start));
        if (actual != crc)
            throw FormatError("summary CRC mismatch (footer says " + std::to_string(crc) + ")");
    }
    const std::uint64_t summary_end = offsets_start != 0 ? offsets_start : footer_at;
    const std::string_view summary = file().substr(summary_start, summary_end - summary_start);
    for (std::uint64_t pos = 0; pos < summary.size();) {
        const auto rec = next_record(summary, pos, summary_start);
        if (!rec) bad("summary record" + at_text(summary_start + pos) + " runs past the summary");
        switch (rec->op) {
            case Op::schema:
                add_schema(parse_schema(rec->content, rec->offset));
                break;
            case Op::channel:
                add_channel(parse_channel(rec->content, rec->offset));
                break;
            case Op::chunk_index:
                chunks_.push_back(parse_chunk_index(rec->content, rec->offset));
                break;
            case Op::statistics:
                statistics_ = parse_statistics(rec->content, rec->offset);
                break;
            case Op::metadata_index: {
                ByteReader r(rec->content, "metadata index", rec->offset);
                const std::uint64_t at = r.u64();
                const auto md = next_record(file(), at);
                if (!md || md->op != Op::metadata)
                    bad("metadata index" + at_text(rec->offset) + " points to no metadata");
                ByteReader m(md->content, "metadata", md->offset);
                std::string name = m.str();
                metadata_[std::move(name)] = m.string_map();
                break;
            }
            default:
                break;  // attachment indexes and records of later versions: not ours
        }
        pos = rec->end - summary_start;
    }
    for (const auto& c : chunks_) {
        if (c.offset < data_start_ || c.length > size_ || c.offset > size_ - c.length) {
            bad("chunk index points" + at_text(c.offset) + " past the end of the file");
        }
    }
    return true;
}

void Reader::scan_data_section(std::string reason, std::string damage) {
    Recovery r;
    r.file_bytes = size_;
    r.reason = std::move(reason);
    r.damage = std::move(damage);
    std::uint64_t pos = data_start_;
    for (;;) {
        const auto rec = next_record(file(), pos);
        if (!rec) break;
        try {
            if (rec->op == Op::schema) add_schema(parse_schema(rec->content, rec->offset));
            if (rec->op == Op::channel) add_channel(parse_channel(rec->content, rec->offset));
            if (rec->op == Op::chunk) {
                ChunkInfo c = parse_chunk_header(rec->content, rec->offset + kRecordHead,
                                                 rec->end - rec->offset);
                chunk_records(
                    c);  // a chunk that does not decompress to its CRC ends what is readable
                chunks_.push_back(std::move(c));
            }
            if (rec->op == Op::message_index && !chunks_.empty()) {
                ByteReader mi(rec->content, "message index", rec->offset);
                chunks_.back().index_offsets[mi.u16()] = rec->offset;
                chunks_.back().index_length += rec->end - rec->offset;
            }
            if (rec->op == Op::metadata) {
                ByteReader m(rec->content, "metadata", rec->offset);
                std::string name = m.str();
                metadata_[std::move(name)] = m.string_map();
            }
        } catch (const FormatError& e) {
            // A record that fits but does not read is damage, not the end of what was written.
            if (r.damage.empty()) r.damage = e.what();
            break;
        }
        pos = rec->end;
        if (rec->op == Op::data_end || rec->op == Op::footer) break;
    }
    r.readable_bytes = pos;
    recovery_ = std::move(r);
}

void Reader::add_schema(Schema s) {
    for (const auto& old : schemas_) {
        if (old.id == s.id) {
            if (!same(old, s)) bad("two different schemas with id " + std::to_string(s.id));
            return;
        }
    }
    schemas_.push_back(std::move(s));
}

void Reader::add_channel(Channel c) {
    for (const auto& old : channels_) {
        if (old.id == c.id) {
            if (!same(old, c)) bad("two different channels with id " + std::to_string(c.id));
            return;
        }
    }
    channels_.push_back(std::move(c));
}

const Channel* Reader::channel(std::string_view topic) const {
    for (const auto& c : channels_) {
        if (c.topic == topic) return &c;
    }
    return nullptr;
}

std::string Reader::inflate(const ChunkInfo& chunk, std::string& out) const {
    try {
        const auto rec = next_record(file(), chunk.offset);
        if (!rec || rec->op != Op::chunk) return "no chunk record there";
        ByteReader r(rec->content, "its header field", rec->offset + kRecordHead);
        r.u64();
        r.u64();
        const std::uint64_t uncompressed = r.u64();
        const std::uint32_t crc = r.u32();
        const std::string compression = r.str();
        const std::string_view records = r.raw(r.u64());
        // The sizes are the file's word: what the compressed bytes can hold bounds what is
        // allocated, checked before allocating it.
        if (compression.empty()) {
            if (uncompressed != records.size()) {
                return "uncompressed, but its header says " + std::to_string(uncompressed) +
                       " bytes for its " + std::to_string(records.size());
            }
            out.assign(records);
        } else if (compression == "zstd") {
            const std::uint64_t most = max_chunk_bytes(records.size());
            if (uncompressed > most) {
                return "its header says it inflates to " + std::to_string(uncompressed) +
                       " bytes from " + std::to_string(records.size()) +
                       " compressed ones, more than the " + std::to_string(most) +
                       " a chunk may (" + std::to_string(kMaxChunkRatio) +
                       " times its compressed size and 1 MiB, at most 1 GiB)";
            }
            const unsigned long long framed =
                ZSTD_getFrameContentSize(records.data(), records.size());
            if (framed == ZSTD_CONTENTSIZE_ERROR) return "its records are not a zstd frame";
            if (framed != ZSTD_CONTENTSIZE_UNKNOWN && framed != uncompressed) {
                return "its zstd frame holds " + std::to_string(framed) +
                       " bytes, its header says " + std::to_string(uncompressed);
            }
            out.resize(uncompressed);
            const std::size_t n =
                ZSTD_decompress(out.data(), out.size(), records.data(), records.size());
            if (ZSTD_isError(n)) return std::string("zstd: ") + ZSTD_getErrorName(n);
            if (n != uncompressed) {
                return "decompressed to " + std::to_string(n) + " bytes, its header says " +
                       std::to_string(uncompressed);
            }
        } else {
            return "unsupported compression '" + compression + "'";
        }
        if (crc != 0) {
            const std::uint32_t actual = crc32(out);
            if (actual != crc) {
                return "CRC mismatch (its header says " + hex32(crc) + ", its records hash to " +
                       hex32(actual) + ")";
            }
        }
        return "";
    } catch (const FormatError& e) {
        return e.what();
    }
}

std::string Reader::chunk_records(const ChunkInfo& chunk) const {
    std::string out;
    if (const std::string why = inflate(chunk, out); !why.empty())
        bad(path_ + ": chunk" + at_text(chunk.offset) + ": " + why);
    return out;
}

void Reader::messages(const ChunkInfo& chunk,
                      const std::function<void(const MessageView&)>& each) const {
    const std::string records = chunk_records(chunk);
    for (std::uint64_t pos = 0; pos < records.size();) {
        const auto rec = next_record(records, pos);
        if (!rec) bad(path_ + ": chunk" + at_text(chunk.offset) + ": a record runs past its end");
        if (rec->op == Op::message) each(parse_message(rec->content, rec->offset));
        pos = rec->end;
    }
}

void Reader::messages(const std::function<void(const MessageView&)>& each) const {
    for (const auto& c : chunks_) messages(c, each);
}

std::size_t Reader::chunk_at(std::uint64_t log_time) const {
    const auto it = std::partition_point(chunks_.begin(), chunks_.end(),
                                         [&](const ChunkInfo& c) { return c.end_time < log_time; });
    return static_cast<std::size_t>(it - chunks_.begin());
}

std::uint64_t Reader::verify() const {
    if (recovery_) bad(path_ + " has no usable summary: " + recovery_->reason);
    const std::uint64_t footer_at = size_ - sizeof kMagic - kFooterRecord;
    ByteReader f(file().substr(footer_at + kRecordHead, 20), "footer", footer_at + kRecordHead);
    const std::uint64_t summary_start = f.u64();

    // The data section, record by record.
    std::vector<Schema> schemas;
    std::vector<Channel> channels;
    std::vector<ChunkInfo> chunks;
    std::map<std::uint16_t, std::uint64_t> counts;
    std::uint64_t messages = 0, first = 0, last = 0, metadata = 0;
    bool data_end = false;
    std::uint64_t pos = data_start_;
    while (pos < summary_start) {
        const auto rec = next_record(file().substr(0, summary_start), pos);
        if (!rec) bad("data section record" + at_text(pos) + " runs past the summary");
        switch (rec->op) {
            case Op::schema: {
                Schema s = parse_schema(rec->content, rec->offset);
                if (s.id == 0) bad("schema id 0" + at_text(rec->offset));
                schemas.push_back(std::move(s));
                break;
            }
            case Op::channel: {
                Channel c = parse_channel(rec->content, rec->offset);
                if (c.schema_id != 0 &&
                    std::none_of(schemas.begin(), schemas.end(),
                                 [&](const Schema& s) { return s.id == c.schema_id; })) {
                    bad("channel '" + c.topic + "'" + at_text(rec->offset) +
                        " names an unknown schema");
                }
                channels.push_back(std::move(c));
                break;
            }
            case Op::chunk: {
                ChunkInfo c = parse_chunk_header(rec->content, rec->offset + kRecordHead,
                                                 rec->end - rec->offset);
                std::string records;
                if (const std::string why = inflate(c, records); !why.empty()) {
                    bad("chunk " + std::to_string(chunks.size() + 1) + " of " +
                        std::to_string(chunks_.size()) + " (" + at_text(c.offset).substr(1) +
                        ", log time " + seconds_text(c.start_time) + " to " +
                        seconds_text(c.end_time) + " s): " + why);
                }
                std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> where;
                std::uint64_t lo = ~std::uint64_t(0), hi = 0;
                for (std::uint64_t p = 0; p < records.size();) {
                    const auto m = next_record(records, p);
                    if (!m) bad("chunk" + at_text(c.offset) + ": a record runs past its end");
                    if (m->op == Op::message) {
                        const MessageView v = parse_message(m->content, m->offset);
                        if (std::none_of(channels.begin(), channels.end(),
                                         [&](const Channel& ch) { return ch.id == v.channel; })) {
                            bad("message" + at_text(c.offset) + " on unknown channel " +
                                std::to_string(v.channel));
                        }
                        where[v.channel].emplace_back(v.log_time, m->offset);
                        lo = std::min(lo, v.log_time);
                        hi = std::max(hi, v.log_time);
                        if (messages == 0) first = last = v.log_time;
                        first = std::min(first, v.log_time);
                        last = std::max(last, v.log_time);
                        ++messages;
                        ++counts[v.channel];
                    }
                    p = m->end;
                }
                if (!where.empty() && (lo != c.start_time || hi != c.end_time)) {
                    bad("chunk" + at_text(c.offset) +
                        ": its time range differs from its messages'");
                }
                // Its message indexes follow it: one per channel, each entry a message's place.
                std::uint64_t q = rec->end;
                while (const auto mi = next_record(file().substr(0, summary_start), q)) {
                    if (mi->op != Op::message_index) break;
                    ByteReader r(mi->content, "message index", mi->offset);
                    const std::uint16_t channel = r.u16();
                    ByteReader entries(r.raw(r.u32()), "message index entries", mi->offset);
                    std::vector<std::pair<std::uint64_t, std::uint64_t>> got;
                    while (!entries.done()) {
                        const std::uint64_t t = entries.u64();
                        got.emplace_back(t, entries.u64());
                    }
                    std::sort(got.begin(), got.end());
                    auto want = where[channel];
                    std::sort(want.begin(), want.end());
                    if (got != want) {
                        bad("message index" + at_text(mi->offset) + " (channel " +
                            std::to_string(channel) + ") does not match the chunk's messages");
                    }
                    c.index_offsets[channel] = mi->offset;
                    c.index_length += mi->end - mi->offset;
                    q = mi->end;
                }
                for (const auto& [channel, list] : where) {
                    if (!c.index_offsets.count(channel)) {
                        bad("chunk" + at_text(c.offset) + " has no message index for channel " +
                            std::to_string(channel));
                    }
                }
                chunks.push_back(std::move(c));
                pos = q;
                continue;
            }
            case Op::message_index:
                bad("message index" + at_text(rec->offset) + " after no chunk");
            case Op::metadata:
                ++metadata;
                break;
            case Op::data_end: {
                ByteReader r(rec->content, "data end", rec->offset);
                const std::uint32_t crc = r.u32();
                if (crc != 0 && crc32(file().substr(0, rec->offset)) != crc)
                    bad("data section CRC mismatch");
                data_end = true;
                break;
            }
            case Op::message:
                bad("message outside a chunk" + at_text(rec->offset) + " (this writer chunks all)");
            default:
                break;
        }
        pos = rec->end;
        if (data_end) break;
    }
    if (!data_end) bad("no data end record before the summary");
    if (pos != summary_start) bad("bytes between data end and the summary" + at_text(pos));

    // The summary must say what the data section holds.
    if (schemas.size() != schemas_.size() ||
        !std::equal(schemas.begin(), schemas.end(), schemas_.begin(),
                    [](auto& a, auto& b) { return same(a, b); })) {
        bad("the summary's schemas differ from the data section's");
    }
    if (channels.size() != channels_.size() ||
        !std::equal(channels.begin(), channels.end(), channels_.begin(),
                    [](auto& a, auto& b) { return same(a, b); })) {
        bad("the summary's channels differ from the data section's");
    }
    if (chunks.size() != chunks_.size()) {
        bad(std::to_string(chunks_.size()) + " chunk indexes for " + std::to_string(chunks.size()) +
            " chunks");
    }
    for (std::size_t k = 0; k < chunks.size(); ++k) {
        const ChunkInfo &a = chunks[k], &b = chunks_[k];
        if (a.offset != b.offset || a.length != b.length || a.start_time != b.start_time ||
            a.end_time != b.end_time || a.compressed != b.compressed ||
            a.uncompressed != b.uncompressed || a.compression != b.compression ||
            a.index_offsets != b.index_offsets || a.index_length != b.index_length) {
            bad("chunk index " + std::to_string(k) + " does not describe the chunk" +
                at_text(a.offset));
        }
    }
    if (!statistics_) bad("no statistics record in the summary");
    const Statistics& s = *statistics_;
    if (s.messages != messages)
        bad("statistics count " + std::to_string(s.messages) + " messages, the file holds " +
            std::to_string(messages));
    if (s.channel_messages != counts)
        bad("statistics' per-channel message counts differ from the file's");
    if (s.chunks != chunks.size() || s.schemas != schemas.size() || s.channels != channels.size() ||
        s.metadata != metadata) {
        bad("statistics' chunk, schema, channel or metadata counts differ from the file's");
    }
    if (messages > 0 && (s.start_time != first || s.end_time != last))
        bad("statistics' time range differs");
    return messages;
}

}  // namespace shoal::mcap
