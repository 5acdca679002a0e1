#include "record/mcap_writer.hpp"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "sim/io/file_rules.hpp"

namespace shoal::mcap {

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
    const auto* p = static_cast<const Bytef*>(data);
    while (size > 0) {  // zlib takes uInt lengths
        const uInt n = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
        crc = static_cast<std::uint32_t>(::crc32(crc, p, n));
        p += n;
        size -= n;
    }
    return crc;
}

Writer::Writer(const std::string& path, WriterOptions options)
    : options_(std::move(options)), path_(path) {
    // "wb" would truncate whatever the name is: a device, a FIFO (and wait for a reader), or the
    // file a symbolic link points to. Only a regular file, or nothing yet, is written.
    check_write_target(path);
    file_ = std::fopen(path.c_str(), "wb");
    if (file_ == nullptr)
        throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    emit(std::string(kMagic, sizeof kMagic));
    ByteWriter header;
    header.str(options_.profile);
    header.str(options_.library);
    emit_record(Op::header, header.bytes());
}

Writer::~Writer() {
    if (file_ == nullptr) return;
    if (!closed_) {
        try {
            flush_chunk();
        } catch (
            const std::exception&) {  // a destructor reports nothing; the file stays recoverable
        }
    }
    std::fclose(file_);
}

void Writer::emit(const std::string& bytes) {
    if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
        throw std::runtime_error("writing " + path_ + ": " + std::strerror(errno));
    }
    data_crc_ = crc32(bytes, data_crc_);
    offset_ += bytes.size();
}

void Writer::emit_record(Op op, const std::string& content) {
    ByteWriter r;
    r.u8(static_cast<std::uint8_t>(op));
    r.u64(content.size());
    r.raw(content);
    emit(r.bytes());
}

std::string Writer::schema_content(const Schema& s) {
    ByteWriter w;
    w.u16(s.id);
    w.str(s.name);
    w.str(s.encoding);
    w.str(s.data);
    return w.bytes();
}

std::string Writer::channel_content(const Channel& c) {
    ByteWriter w;
    w.u16(c.id);
    w.u16(c.schema_id);
    w.str(c.topic);
    w.str(c.message_encoding);
    w.map(c.metadata);
    return w.bytes();
}

std::uint16_t Writer::add_schema(std::string name, std::string encoding, std::string data) {
    if (schemas_.size() >= 0xFFFE) throw std::length_error("too many MCAP schemas");
    Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), std::move(name), std::move(encoding),
             std::move(data)};
    emit_record(Op::schema, schema_content(s));
    schemas_.push_back(std::move(s));
    return schemas_.back().id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string topic,
                                  std::string message_encoding,
                                  std::map<std::string, std::string> metadata) {
    if (schema_id > schemas_.size())
        throw std::invalid_argument("no MCAP schema " + std::to_string(schema_id));
    if (channels_.size() >= 0xFFFF) throw std::length_error("too many MCAP channels");
    Channel c{static_cast<std::uint16_t>(channels_.size()), schema_id, std::move(topic),
              std::move(message_encoding), std::move(metadata)};
    emit_record(Op::channel, channel_content(c));
    channels_.push_back(std::move(c));
    sequence_.push_back(0);
    return channels_.back().id;
}

void Writer::write(std::uint16_t channel, std::uint64_t log_time, std::string_view data) {
    if (channel >= channels_.size())
        throw std::invalid_argument("no MCAP channel " + std::to_string(channel));
    if (chunk_.size() == 0) chunk_start_ = chunk_end_ = log_time;
    chunk_start_ = std::min(chunk_start_, log_time);
    chunk_end_ = std::max(chunk_end_, log_time);
    chunk_index_[channel].emplace_back(log_time, chunk_.size());
    const std::size_t at = chunk_.open(Op::message);
    chunk_.u16(channel);
    chunk_.u32(sequence_[channel]++);
    chunk_.u64(log_time);
    chunk_.u64(log_time);  // publish time: the simulation publishes as it logs
    chunk_.raw(data);
    chunk_.close(at);

    if (message_count_ == 0) first_time_ = last_time_ = log_time;
    first_time_ = std::min(first_time_, log_time);
    last_time_ = std::max(last_time_, log_time);
    ++message_count_;
    ++channel_counts_[channel];
    if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void Writer::flush_chunk() {
    if (chunk_.size() > 0) {
        const std::string& records = chunk_.bytes();
        std::string compressed(ZSTD_compressBound(records.size()), '\0');
        const std::size_t n = ZSTD_compress(compressed.data(), compressed.size(), records.data(),
                                            records.size(), options_.zstd_level);
        if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
        compressed.resize(n);

        ChunkIndex index;
        index.start = chunk_start_;
        index.end = chunk_end_;
        index.offset = offset_;
        index.compressed = n;
        index.uncompressed = records.size();
        ByteWriter chunk;
        chunk.u64(chunk_start_);
        chunk.u64(chunk_end_);
        chunk.u64(records.size());
        chunk.u32(crc32(records));
        chunk.str("zstd");
        chunk.u64(n);
        chunk.raw(compressed);
        emit_record(Op::chunk, chunk.bytes());
        index.length = offset_ - index.offset;

        const std::uint64_t indexes_at = offset_;
        for (const auto& [channel, entries] : chunk_index_) {
            index.index_offsets[channel] = offset_;
            ByteWriter mi;
            mi.u16(channel);
            mi.u32(static_cast<std::uint32_t>(entries.size() * 16));
            for (const auto& [time, at] : entries) {
                mi.u64(time);
                mi.u64(at);
            }
            emit_record(Op::message_index, mi.bytes());
        }
        index.index_length = offset_ - indexes_at;
        chunk_indexes_.push_back(std::move(index));
        chunk_ = ByteWriter{};
        chunk_index_.clear();
    }
    if (std::fflush(file_) != 0)
        throw std::runtime_error("writing " + path_ + ": " + std::strerror(errno));
}

void Writer::add_metadata(std::string name, std::map<std::string, std::string> values) {
    ByteWriter m;
    m.str(name);
    m.map(values);
    const std::uint64_t at = offset_;
    emit_record(Op::metadata, m.bytes());
    metadata_at_.emplace_back(at, offset_ - at);
    metadata_names_.push_back(std::move(name));
}

void Writer::close() {
    if (closed_) return;
    flush_chunk();
    ByteWriter end;
    end.u32(data_crc_);
    emit_record(Op::data_end, end.bytes());

    // The summary, grouped by opcode; each group's place goes in a summary offset record.
    const std::uint64_t summary_start = offset_;
    ByteWriter summary;
    std::vector<std::tuple<Op, std::uint64_t, std::uint64_t>> groups;
    auto group = [&](Op op, auto&& each) {
        const std::uint64_t start = summary_start + summary.size();
        each();
        const std::uint64_t length = summary_start + summary.size() - start;
        if (length > 0) groups.emplace_back(op, start, length);
    };
    auto record = [&](Op op, const std::string& content) {
        summary.u8(static_cast<std::uint8_t>(op));
        summary.u64(content.size());
        summary.raw(content);
    };
    group(Op::schema, [&] {
        for (const auto& s : schemas_) record(Op::schema, schema_content(s));
    });
    group(Op::channel, [&] {
        for (const auto& c : channels_) record(Op::channel, channel_content(c));
    });
    group(Op::statistics, [&] {
        ByteWriter st;
        st.u64(message_count_);
        st.u16(static_cast<std::uint16_t>(schemas_.size()));
        st.u32(static_cast<std::uint32_t>(channels_.size()));
        st.u32(0);  // attachments
        st.u32(static_cast<std::uint32_t>(metadata_at_.size()));
        st.u32(static_cast<std::uint32_t>(chunk_indexes_.size()));
        st.u64(first_time_);
        st.u64(last_time_);
        ByteWriter counts;
        for (const auto& [channel, count] : channel_counts_) {
            counts.u16(channel);
            counts.u64(count);
        }
        st.str(counts.bytes());
        record(Op::statistics, st.bytes());
    });
    group(Op::chunk_index, [&] {
        for (const auto& c : chunk_indexes_) {
            ByteWriter ci;
            ci.u64(c.start);
            ci.u64(c.end);
            ci.u64(c.offset);
            ci.u64(c.length);
            ByteWriter offsets;
            for (const auto& [channel, at] : c.index_offsets) {
                offsets.u16(channel);
                offsets.u64(at);
            }
            ci.str(offsets.bytes());
            ci.u64(c.index_length);
            ci.str("zstd");
            ci.u64(c.compressed);
            ci.u64(c.uncompressed);
            record(Op::chunk_index, ci.bytes());
        }
    });
    group(Op::metadata_index, [&] {
        for (std::size_t k = 0; k < metadata_at_.size(); ++k) {
            ByteWriter mi;
            mi.u64(metadata_at_[k].first);
            mi.u64(metadata_at_[k].second);
            mi.str(metadata_names_[k]);
            record(Op::metadata_index, mi.bytes());
        }
    });
    const std::uint64_t summary_offset_start = summary_start + summary.size();
    for (const auto& [op, start, length] : groups) {
        ByteWriter so;
        so.u8(static_cast<std::uint8_t>(op));
        so.u64(start);
        so.u64(length);
        record(Op::summary_offset, so.bytes());
    }
    // Footer: the CRC covers the summary, the summary offsets and the footer up to this field.
    summary.u8(static_cast<std::uint8_t>(Op::footer));
    summary.u64(20);
    summary.u64(summary_start);
    summary.u64(summary_offset_start);
    summary.u32(crc32(summary.bytes()));
    summary.raw(std::string_view(kMagic, sizeof kMagic));
    emit(summary.bytes());
    if (std::fflush(file_) != 0)
        throw std::runtime_error("writing " + path_ + ": " + std::strerror(errno));
    closed_ = true;
}

}  // namespace shoal::mcap
