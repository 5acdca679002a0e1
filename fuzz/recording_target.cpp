// A recording as `shoal replay` opens it: the MCAP reader (summary or, without one, a scan of the
// data section), its full verify(), every message, then the shoal layer on top (mission
// revisions, the sample index, each sample decoded). The reader maps a file, so the input goes to
// a scratch file of this process first. mcap::FormatError (not MCAP, or inconsistent) and
// std::invalid_argument (MCAP, but not a shoal recording) are its refusals; anything else that
// escapes, and any sanitizer report, is a finding.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz/support.hpp"
#include "fuzz/targets.hpp"
#include "record/mcap_reader.hpp"
#include "record/recording.hpp"

namespace shoal::fuzz {

namespace {

// Decoding every sample of a large input would measure the decoder, not find bugs.
constexpr std::size_t kSamplesDecoded = 64;

const std::string& scratch_path() {
    static const std::string path =
        "/tmp/shoal-fuzz-recording-" + std::to_string(::getpid()) + ".mcap";
    return path;
}

void write_file(const std::string& path, std::string_view data) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
}

}  // namespace

std::string recording_input(std::string_view data) {
    return guarded([&]() -> std::string {
        const std::string& path = scratch_path();
        write_file(path, data);
        try {
            const mcap::Reader reader(path);
            try {
                reader.verify();
            } catch (const mcap::FormatError&) {
            }
            try {
                reader.messages([](const mcap::MessageView&) {});
            } catch (const mcap::FormatError&) {
            }
        } catch (const mcap::FormatError&) {
        }
        try {
            const Recording rec(path);
            for (const auto& revision : rec.missions()) rec.mission_at(revision.log_time);
            rec.sample_index_at(rec.end_time());
            const std::size_t n = std::min(rec.size(), kSamplesDecoded);
            rec.samples(0, n, [](std::size_t, const recording::Sample&) {});
        } catch (const mcap::FormatError&) {
        } catch (const std::invalid_argument&) {
        }
        std::filesystem::remove(path);
        return "";
    });
}

}  // namespace shoal::fuzz
