// Writes the recording target's seed corpus (scripts/fuzz.sh): the paper mission's first
// seconds recorded as `shoal run --record` records them, with chunks small enough that a seed
// holds several (the chunk index and seeking paths), once with the messages channel, and a copy
// cut mid-chunk (the recovery path of a recording killed mid-run).
//   fuzz_make_recordings OUT_FOLDER
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "record/recorder.hpp"
#include "sim/live/run.hpp"
#include "sim/mission/mission_json.hpp"

namespace {

void record(const std::string& path, double t_end, bool messages) {
    shoal::Mission m = shoal::load_mission_file(SHOAL_SOURCE_DIR "/missions/paper.json");
    m.time.end = t_end;
    shoal::RecorderOptions o;
    o.path = path;
    o.messages = messages;
    o.when_full = shoal::RecorderOptions::WhenFull::block;
    o.writer.chunk_size = 4096;
    shoal::Recorder recorder(o);
    shoal::RunOptions run;
    run.observer = &recorder;
    shoal::run_mission(m, run);
    const shoal::RecorderStats stats = recorder.finish();
    if (!stats.error.empty()) throw std::runtime_error(path + ": " + stats.error);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: fuzz_make_recordings OUT_FOLDER\n");
        return 2;
    }
    try {
        const std::filesystem::path out = argv[1];
        std::filesystem::create_directories(out);
        record((out / "paper-2s.mcap").string(), 2.0, false);
        record((out / "paper-1s-messages.mcap").string(), 1.0, true);
        std::ifstream in(out / "paper-2s.mcap", std::ios::binary);
        const std::string whole((std::istreambuf_iterator<char>(in)), {});
        std::ofstream cut(out / "paper-2s-cut.mcap", std::ios::binary);
        cut.write(whole.data(), static_cast<std::streamsize>(whole.size() * 3 / 5));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fuzz_make_recordings: %s\n", e.what());
        return 1;
    }
    return 0;
}
