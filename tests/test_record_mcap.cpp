// The MCAP writer and reader (record/mcap_*): what is written reads back, the summary describes
// the data section, and damage (a flipped byte, a cut file) is caught or recovered as designed;
// a chunk cannot make the reader allocate more than its compressed size can hold; only regular
// files of at most kMaxRecordingBytes are read, and only regular files written.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zstd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "record/mcap_reader.hpp"
#include "record/mcap_writer.hpp"
#include "sim/io/file_rules.hpp"
#include "tests/support/bytes_file.hpp"

namespace shoal::mcap {
namespace {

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

// A file without its summary (a writer that did not finish) and a flipped byte in its second
// chunk: the scan stops there, and says it stopped at damage, not at the cut.
TEST(Mcap, AScanThatStopsAtADamagedChunkSaysSo) {
    const std::string path = temp_path("scan-flip.mcap");
    write_file(path, 200, false);
    std::uint64_t at = 0;
    {
        Reader clean(path);
        ASSERT_TRUE(clean.recovery());
        EXPECT_EQ(clean.recovery()->damage, "");
        ASSERT_GE(clean.chunks().size(), 3u);
        at = clean.chunks()[1].offset;
    }
    std::string bytes = slurp(path);
    bytes[at + 9 + 24] ^= 0x01;  // its CRC
    spit(path, bytes);
    Reader r(path);
    ASSERT_TRUE(r.recovery());
    EXPECT_EQ(r.chunks().size(), 1u);
    EXPECT_EQ(r.recovery()->readable_bytes, at);
    const std::string& damage = r.recovery()->damage;
    EXPECT_NE(damage.find(path + ": chunk at byte " + std::to_string(at) + ": CRC mismatch"),
              std::string::npos)
        << damage;
    std::filesystem::remove(path);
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
    EXPECT_NE(r.recovery()->damage.find("summary CRC"), std::string::npos) << r.recovery()->damage;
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
    EXPECT_EQ(r.recovery()->damage, "");  // cut short, not damaged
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

// A file of magic, header and one chunk whose header says it inflates to 1 GiB - 1 bytes, with a
// zstd frame that does not say its size (ZSTD_CONTENTSIZE_UNKNOWN) and holds one small message:
// no footer, so the reader scans it. `chunk_at` is where the chunk record starts.
std::string file_with_a_lying_chunk(std::uint64_t& chunk_at) {
    ByteWriter records;
    const std::size_t m = records.open(Op::message);
    records.u16(1);
    records.u32(0);
    records.u64(0);
    records.u64(0);
    records.raw("{}");
    records.close(m);
    ZSTD_CCtx* cctx = ZSTD_createCCtx();
    ZSTD_CCtx_setParameter(cctx, ZSTD_c_contentSizeFlag, 0);
    std::string frame(ZSTD_compressBound(records.size()), '\0');
    const std::size_t n =
        ZSTD_compress2(cctx, frame.data(), frame.size(), records.bytes().data(), records.size());
    ZSTD_freeCCtx(cctx);
    EXPECT_FALSE(ZSTD_isError(n));
    frame.resize(n);
    EXPECT_EQ(ZSTD_getFrameContentSize(frame.data(), frame.size()), ZSTD_CONTENTSIZE_UNKNOWN);

    ByteWriter w;
    w.raw(std::string_view(kMagic, sizeof kMagic));
    const std::size_t h = w.open(Op::header);
    w.str("");
    w.str("test");
    w.close(h);
    chunk_at = w.size();
    const std::size_t c = w.open(Op::chunk);
    w.u64(0);
    w.u64(0);
    w.u64((std::uint64_t(1) << 30) - 1);  // uncompressed size
    w.u32(0);                             // no CRC
    w.str("zstd");
    w.u64(frame.size());
    w.raw(frame);
    w.close(c);
    return w.bytes();
}

// The reader refuses such a chunk before allocating what it asks for. Checked in a child
// process whose address space is limited to what it already has and 256 MiB more: reading the
// chunk must be a FormatError naming the chunk and the bound, not a std::bad_alloc.
TEST(Mcap, AChunkCannotAllocateMoreThanItsCompressedSizeCanHold) {
    std::uint64_t chunk_at = 0;
    const std::string path = temp_path("lying-chunk.mcap");
    spit(path, file_with_a_lying_chunk(chunk_at));
    int pipe_fds[2];
    ASSERT_EQ(::pipe(pipe_fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        ::close(pipe_fds[0]);
        long pages = 0;
        std::ifstream("/proc/self/statm") >> pages;
        const rlim_t limit = rlim_t(pages) * rlim_t(::sysconf(_SC_PAGESIZE)) + (rlim_t(256) << 20);
        const rlimit rl{limit, limit};
        int code = 0;
        std::string message;
        if (::setrlimit(RLIMIT_AS, &rl) != 0) {
            code = 20;
        } else {
            try {
                const Reader r(path);
                ChunkInfo chunk;
                chunk.offset = chunk_at;
                r.chunk_records(chunk);
                code = 21;  // accepted
            } catch (const FormatError& e) {
                message = e.what();
            } catch (const std::bad_alloc&) {
                code = 22;
                message = "std::bad_alloc";
            } catch (const std::exception& e) {
                code = 23;
                message = e.what();
            }
        }
        [[maybe_unused]] const ssize_t written =
            ::write(pipe_fds[1], message.data(), message.size());
        ::_exit(code);
    }
    ::close(pipe_fds[1]);
    std::string message;
    char buf[512];
    for (ssize_t n; (n = ::read(pipe_fds[0], buf, sizeof buf)) > 0;) message.append(buf, n);
    ::close(pipe_fds[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << message;
    EXPECT_NE(message.find("chunk at byte " + std::to_string(chunk_at)), std::string::npos)
        << message;
    EXPECT_NE(message.find("1073741823"), std::string::npos) << message;
    EXPECT_NE(message.find("compressed"), std::string::npos) << message;
    std::filesystem::remove(path);
}

// Only a regular file of at most kMaxRecordingBytes is opened (sim/io/file_rules.hpp): a device
// would map as an empty or endless file, a FIFO would block the open.
TEST(Mcap, ADeviceOrAFileOverTheLimitIsRefusedNamingWhy) {
    try {
        Reader r("/dev/zero");
        FAIL() << "opened /dev/zero";
    } catch (const FileRefused& e) {
        EXPECT_NE(std::string(e.what()).find("/dev/zero"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("character device"), std::string::npos) << e.what();
    }
    // A sparse file one byte over the limit: no disk space, only its size.
    const std::string big = temp_path("too-big.mcap");
    std::ofstream(big, std::ios::binary) << std::string(kMagic, sizeof kMagic);
    std::filesystem::resize_file(big, kMaxRecordingBytes + 1);
    try {
        Reader r(big);
        FAIL() << "opened a file of " << kMaxRecordingBytes + 1 << " bytes";
    } catch (const FileRefused& e) {
        EXPECT_NE(std::string(e.what()).find(big), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("more than the " + std::to_string(kMaxRecordingBytes)),
                  std::string::npos)
            << e.what();
    }
    std::filesystem::remove(big);
}

// The writer checks its target first (check_write_target): a symbolic link is refused, and the
// file it points to is left as it was.
TEST(Mcap, TheWriterRefusesALinkOrADevice) {
    const std::string target = temp_path("link-target.txt"), link = temp_path("link.mcap");
    spit(target, "keep me");
    std::filesystem::remove(link);
    std::filesystem::create_symlink(target, link);
    EXPECT_THROW(Writer{link}, FileRefused);
    EXPECT_EQ(slurp(target), "keep me");
    EXPECT_THROW(Writer{"/dev/null"}, FileRefused);
    std::filesystem::remove(link);
    std::filesystem::remove(target);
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
