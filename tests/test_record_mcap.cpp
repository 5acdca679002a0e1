// The MCAP writer and reader (record/mcap_*): what is written reads back, the summary describes
// the data section, and damage (a flipped byte, a cut file) is caught or recovered as designed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "record/mcap_reader.hpp"
#include "record/mcap_writer.hpp"

namespace shoal::mcap {
namespace {

std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() /
            ("shoal-test-" + std::to_string(::getpid()) + "-" + name))
        .string();
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

void spit(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
}

// Two channels, `count` messages each, small chunks so that there are many.
void write_file(const std::string& path, int count, bool close = true) {
    WriterOptions o;
    o.chunk_size = 4096;
    Writer w(path, o);
    const auto schema = w.add_schema("test.Value", "jsonschema", R"({"type":"object"})");
    const auto a = w.add_channel(schema, "/a", "json");
    const auto b = w.add_channel(schema, "/b", "json", {{"k", "v"}});
    for (int k = 0; k < count; ++k) {
        w.write(a, 1000u * k, "{\"a\":" + std::to_string(k) + "}");
        if (k % 2 == 0) w.write(b, 1000u * k + 1, "{\"b\":" + std::to_string(k) + "}");
    }
    if (close) {
        w.add_metadata("meta", {{"x", "1"}});
        w.close();
    }
}

TEST(Mcap, WrittenFileReadsBackAndVerifies) {
    const std::string path = temp_path("roundtrip.mcap");
    write_file(path, 500);
    Reader r(path);
    EXPECT_FALSE(r.recovery());
    ASSERT_EQ(r.channels().size(), 2u);
    EXPECT_EQ(r.channels()[1].metadata.at("k"), "v");
    ASSERT_EQ(r.schemas().size(), 1u);
    EXPECT_GT(r.chunks().size(), 3u);
    ASSERT_TRUE(r.statistics());
    EXPECT_EQ(r.statistics()->messages, 750u);
    EXPECT_EQ(r.statistics()->channel_messages.at(0), 500u);
    EXPECT_EQ(r.metadata().at("meta").at("x"), "1");
    EXPECT_EQ(r.verify(), 750u);

    std::vector<std::uint64_t> times;
    r.messages([&](const MessageView& m) {
        if (m.channel == 0) times.push_back(m.log_time);
    });
    ASSERT_EQ(times.size(), 500u);
    for (std::size_t k = 0; k < times.size(); ++k) EXPECT_EQ(times[k], 1000u * k);

    // Seeking by the chunk index: the chunk found holds the time asked for.
    const std::size_t c = r.chunk_at(250'000);
    ASSERT_LT(c, r.chunks().size());
    EXPECT_LE(r.chunks()[c].start_time, 250'000u);
    EXPECT_GE(r.chunks()[c].end_time, 250'000u);
    std::filesystem::remove(path);
}

// A refused file releases its mapping: more refusals than the kernel allows mappings
// (vm.max_map_count, 65 530 by default) must all be FormatErrors, never "cannot map" (the
// recording fuzz target's second finding).
TEST(Mcap, ARefusedFileLeavesNoMappingBehind) {
    const std::string path = temp_path("not-mcap.bin");
    std::ofstream(path, std::ios::binary) << "not an MCAP file, but long enough to be mapped";
    for (int k = 0; k < 70000; ++k) {
        try {
            mcap::Reader reader(path);
            FAIL() << "accepted";
        } catch (const mcap::FormatError&) {
        }
    }
    std::filesystem::remove(path);
}

TEST(Mcap, StartsAndEndsWithTheMagic) {
    const std::string path = temp_path("magic.mcap");
    write_file(path, 3);
    const std::string bytes = slurp(path);
    EXPECT_EQ(bytes.substr(0, 8), std::string(kMagic, 8));
    EXPECT_EQ(bytes.substr(bytes.size() - 8), std::string(kMagic, 8));
    std::filesystem::remove(path);
}

TEST(Mcap, AFlippedByteInAChunkFailsItsCrc) {
    const std::string path = temp_path("flip.mcap");
    write_file(path, 200);
    std::string bytes = slurp(path);
    Reader clean(path);
    const ChunkInfo chunk = clean.chunks()[1];
    bytes[chunk.offset + chunk.length - 10] ^= 0x5A;  // inside its compressed records
    const std::string bad = temp_path("flip-bad.mcap");
    spit(bad, bytes);
    Reader r(bad);
    EXPECT_THROW(r.verify(), FormatError);
    EXPECT_THROW(r.chunk_records(r.chunks()[1]), FormatError);
    std::filesystem::remove(path);
    std::filesystem::remove(bad);
}

TEST(Mcap, AFlippedByteInTheSummaryIsCaughtAndTheDataSectionStillReads) {
    const std::string path = temp_path("summary.mcap");
    write_file(path, 200);
    std::string bytes = slurp(path);
    bytes[bytes.size() - 8 - 29 - 40] ^= 0x01;  // inside the summary offsets
    spit(path, bytes);
    Reader r(path);
    ASSERT_TRUE(r.recovery());
    EXPECT_NE(r.recovery()->reason.find("summary CRC"), std::string::npos) << r.recovery()->reason;
    std::size_t n = 0;
    r.messages([&](const MessageView&) { ++n; });
    EXPECT_EQ(n, 300u);
    std::filesystem::remove(path);
}

TEST(Mcap, WrongStatisticsFailVerify) {
    const std::string path = temp_path("stats.mcap");
    write_file(path, 10);
    std::string bytes = slurp(path);
    // The statistics record starts with its message count (15) after opcode 0x0B and length.
    const std::string needle = std::string("\x0B", 1);
    Reader clean(path);
    const std::size_t stats =
        bytes.find(needle, clean.chunks().back().offset + clean.chunks().back().length);
    ASSERT_NE(stats, std::string::npos);
    std::size_t at = stats;
    for (; at < bytes.size(); at = bytes.find(needle, at + 1)) {
        if (static_cast<unsigned char>(bytes[at + 9]) == 15 && bytes[at + 10] == 0) break;
    }
    ASSERT_LT(at, bytes.size());
    bytes[at + 9] = 16;
    // Keep the summary CRC right, so that only the statistics are wrong.
    const std::uint64_t footer = bytes.size() - 8 - 29;
    std::uint64_t summary_start = 0;
    for (int k = 0; k < 8; ++k)
        summary_start |= std::uint64_t(static_cast<unsigned char>(bytes[footer + 9 + k]))
                         << (8 * k);
    const std::uint32_t crc =
        crc32(std::string_view(bytes).substr(summary_start, footer + 25 - summary_start));
    for (int k = 0; k < 4; ++k) bytes[footer + 25 + k] = static_cast<char>((crc >> (8 * k)) & 0xFF);
    spit(path, bytes);
    Reader r(path);
    ASSERT_FALSE(r.recovery());
    EXPECT_THROW(r.verify(), FormatError);
    std::filesystem::remove(path);
}

TEST(Mcap, AFileCutMidChunkRecoversItsCompleteChunks) {
    const std::string path = temp_path("cut.mcap");
    write_file(path, 400);
    Reader whole(path);
    const ChunkInfo last = whole.chunks().back();
    std::string bytes = slurp(path);
    // Cut in the middle of the last chunk: every chunk before it stays readable.
    bytes.resize(last.offset + last.length / 2);
    const std::string cut = temp_path("cut-short.mcap");
    spit(cut, bytes);
    Reader r(cut);
    ASSERT_TRUE(r.recovery());
    EXPECT_EQ(r.chunks().size(), whole.chunks().size() - 1);
    EXPECT_EQ(r.recovery()->readable_bytes, last.offset);
    EXPECT_EQ(r.recovery()->file_bytes, bytes.size());
    EXPECT_EQ(r.channels().size(), 2u);
    std::size_t n = 0;
    r.messages([&](const MessageView&) { ++n; });
    EXPECT_GT(n, 0u);
    EXPECT_LT(n, 600u);
    EXPECT_THROW(r.verify(), FormatError);  // a cut file is readable, not valid
    std::filesystem::remove(path);
    std::filesystem::remove(cut);
}

TEST(Mcap, AWriterDestroyedWithoutCloseLeavesARecoverableFile) {
    const std::string path = temp_path("unclosed.mcap");
    write_file(path, 100, false);
    Reader r(path);
    ASSERT_TRUE(r.recovery());
    std::size_t n = 0;
    r.messages([&](const MessageView&) { ++n; });
    EXPECT_EQ(n, 150u);  // the destructor wrote the open chunk
    std::filesystem::remove(path);
}

TEST(Mcap, NotAnMcapFileIsRefusedWithItsReason) {
    const std::string path = temp_path("not.mcap");
    spit(path, "{\"this\": \"is json\"}");
    try {
        Reader r(path);
        FAIL() << "accepted a JSON file";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("not an MCAP file"), std::string::npos) << e.what();
    }
    EXPECT_THROW(Reader(temp_path("does-not-exist.mcap")), std::runtime_error);
    std::filesystem::remove(path);
}

}  // namespace
}  // namespace shoal::mcap
