// MCAP's serialisation (https://mcap.dev/spec, "Serialization"): little-endian integers,
// uint32-length-prefixed strings, byte arrays and maps, `<opcode u8><length u64><content>`
// records. One writer and one bounds-checked reader shared by record/mcap_writer.cpp and
// record/mcap_reader.cpp, so that both sides spell every field the same way.
#pragma once

#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace shoal::mcap {

inline constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Op : std::uint8_t {
    header = 0x01,
    footer = 0x02,
    schema = 0x03,
    channel = 0x04,
    message = 0x05,
    chunk = 0x06,
    message_index = 0x07,
    chunk_index = 0x08,
    attachment = 0x09,
    attachment_index = 0x0A,
    statistics = 0x0B,
    metadata = 0x0C,
    metadata_index = 0x0D,
    summary_offset = 0x0E,
    data_end = 0x0F,
};

// What a malformed file gets: where (byte offset in the file or chunk) and what.
struct FormatError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The standard CRC-32 (zlib's), which MCAP uses everywhere.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);
inline std::uint32_t crc32(std::string_view s, std::uint32_t crc = 0) {
    return crc32(s.data(), s.size(), crc);
}

class ByteWriter {
  public:
    std::string& bytes() { return out_; }
    std::size_t size() const { return out_.size(); }

    void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
    void u16(std::uint16_t v) { le(v, 2); }
    void u32(std::uint32_t v) { le(v, 4); }
    void u64(std::uint64_t v) { le(v, 8); }
    void raw(std::string_view s) { out_.append(s); }
    void str(std::string_view s) {
        u32(checked32(s.size()));
        raw(s);
    }
    void map(const std::map<std::string, std::string>& m) {
        ByteWriter inner;
        for (const auto& [k, v] : m) {
            inner.str(k);
            inner.str(v);
        }
        str(inner.out_);
    }
    // Opens a record; close() writes its length once the content is in.
    std::size_t open(Op op) {
        u8(static_cast<std::uint8_t>(op));
        const std::size_t at = out_.size();
        u64(0);
        return at;
    }
    void close(std::size_t at) {
        const std::uint64_t n = out_.size() - at - 8;
        for (int k = 0; k < 8; ++k) out_[at + k] = static_cast<char>((n >> (8 * k)) & 0xFF);
    }

  private:
    static std::uint32_t checked32(std::size_t n) {
        if (n > 0xFFFFFFFFu)
            throw std::length_error("an MCAP string or array is longer than 4 GiB");
        return static_cast<std::uint32_t>(n);
    }
    void le(std::uint64_t v, int n) {
        for (int k = 0; k < n; ++k) out_.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
    }
    std::string out_;
};

// Reads fields from a span, throwing FormatError (naming `what` and the offset) past its end.
class ByteReader {
  public:
    ByteReader(std::string_view data, std::string what, std::uint64_t base = 0)
        : data_(data), what_(std::move(what)), base_(base) {}

    std::size_t pos() const { return pos_; }
    std::size_t left() const { return data_.size() - pos_; }
    bool done() const { return pos_ == data_.size(); }

    std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
    std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
    std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
    std::uint64_t u64() { return le(8); }
    std::string_view raw(std::uint64_t n) {
        need(n);
        const std::string_view s = data_.substr(pos_, n);
        pos_ += n;
        return s;
    }
    std::string_view rest() { return raw(left()); }
    std::string str() { return std::string(raw(u32())); }
    std::map<std::string, std::string> string_map() {
        ByteReader inner(raw(u32()), what_, base_ + pos_);
        std::map<std::string, std::string> m;
        while (!inner.done()) {
            std::string k = inner.str();
            m[std::move(k)] = inner.str();
        }
        return m;
    }
    std::map<std::uint16_t, std::uint64_t> id_map() {
        ByteReader inner(raw(u32()), what_, base_ + pos_);
        std::map<std::uint16_t, std::uint64_t> m;
        while (!inner.done()) {
            const std::uint16_t k = inner.u16();
            m[k] = inner.u64();
        }
        return m;
    }
    [[noreturn]] void fail(const std::string& why) const {
        throw FormatError(what_ + " at byte " + std::to_string(base_ + pos_) + ": " + why);
    }

  private:
    void need(std::uint64_t n) const {
        if (n > left())
            fail("needs " + std::to_string(n) + " bytes, " + std::to_string(left()) + " left");
    }
    std::uint64_t le(int n) {
        need(static_cast<std::uint64_t>(n));
        std::uint64_t v = 0;
        for (int k = 0; k < n; ++k)
            v |= std::uint64_t(static_cast<unsigned char>(data_[pos_ + k])) << (8 * k);
        pos_ += static_cast<std::size_t>(n);
        return v;
    }
    std::string_view data_;
    std::string what_;
    std::uint64_t base_ = 0;
    std::size_t pos_ = 0;
};

}  // namespace shoal::mcap
