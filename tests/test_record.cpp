// Recordings (record/): a run or a live session recorded to MCAP replays bit for bit through
// `verify_recording`, which also names the first sample that differs when one does, in its state
// hash or in any recorded value; `shoal replay FILE` reads every chunk before it says what the
// file holds, and names the first damaged one; a recording cut by kill -9 still opens up to its
// last complete chunk.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "record/recorder.hpp"
#include "record/recording.hpp"
#include "record/verify.hpp"
#include "sim/live/run.hpp"
#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "tests/support/bytes_file.hpp"
#include "tests/support/missions.hpp"

namespace shoal {
namespace {

RecorderOptions recording_to(const std::string& path, bool messages = false) {
    RecorderOptions o;
    o.path = path;
    o.messages = messages;
    o.when_full = RecorderOptions::WhenFull::block;
    return o;
}

// Copies a recording message by message through `edit` (which may change or drop one).
void copy_recording(const std::string& from, const std::string& to,
                    const std::function<bool(std::string_view topic, std::string& data)>& edit) {
    mcap::Reader in(from);
    mcap::Writer out(to);
    for (const auto& s : in.schemas()) out.add_schema(s.name, s.encoding, s.data);
    for (const auto& c : in.channels())
        out.add_channel(c.schema_id, c.topic, c.message_encoding, c.metadata);
    in.messages([&](const mcap::MessageView& m) {
        std::string data(m.data);
        if (edit(in.channels()[m.channel].topic, data)) out.write(m.channel, m.log_time, data);
    });
    out.close();
}

// `shoal ARGS` with its standard output and error in `output`; its exit code (-1: a signal).
int run_shoal(const std::string& args, std::string& output) {
    const std::string command = std::string(SHOAL_BINARY) + " " + args + " 2>&1 </dev/null";
    FILE* out = popen(command.c_str(), "r");
    if (out == nullptr) return -1;
    output.clear();
    char buf[512];
    while (fgets(buf, sizeof buf, out)) output += buf;
    const int status = pclose(out);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Record, ARunRecordsEverySampleAndVerifies) {
    const std::string path = temp_path("run.mcap");
    Recorder recorder(recording_to(path));
    RunOptions options;
    options.observer = &recorder;
    const RunResult result = run_mission(paper_until(30), options);
    const RecorderStats stats = recorder.finish();
    EXPECT_TRUE(stats.error.empty()) << stats.error;
    EXPECT_EQ(stats.dropped, 0);

    const Recording rec(path);
    EXPECT_FALSE(rec.recovery());
    EXPECT_EQ(rec.file().verify(), stats.messages);
    ASSERT_EQ(rec.size(),
              60u);  // t = 0, 0.5, ..., 29.5 with T = 0.5 (the run ends before t = 30's)
    EXPECT_EQ(static_cast<long>(rec.size()), stats.samples);
    ASSERT_EQ(rec.missions().size(), 1u);
    EXPECT_EQ(mission_to_json(rec.missions()[0].mission), mission_to_json(paper_until(30)));

    // The recorded sample is the world's, value for value.
    const recording::Sample first = rec.sample(0), last = rec.sample(rec.size() - 1);
    EXPECT_EQ(first.record.t, 0.0);
    EXPECT_EQ(last.record.t, 29.5);
    EXPECT_EQ(first.record.eta.cols(), 5);
    long events = 0;
    for (std::size_t k = 0; k < rec.size(); ++k) {
        for (const char e : rec.sample(k).record.event) events += e;
    }
    long reported = 0;
    for (const auto& f : result.metrics.followers) reported += f.events;
    EXPECT_EQ(events, reported);

    const VerifyResult v = verify_recording(rec);
    EXPECT_TRUE(v.ok()) << v.problem;
    EXPECT_EQ(v.samples, rec.size());
    std::filesystem::remove(path);
}

TEST(Record, ALiveSessionWithAnOffsetAndADelayEditMidRunVerifiesBitForBit) {
    const std::string path = temp_path("live.mcap");
    Recorder recorder(recording_to(path, true));
    RunnerOptions options;
    options.observer = &recorder;
    options.rtf = 0.0;  // as fast as possible: the edits land wherever the thread is
    options.start_paused = true;
    {
        Runner runner(paper_until(90), options);
        ASSERT_TRUE(runner.run_command(command::Step{true, 40}).ok());  // to t = 20 s
        Mission offset = runner.mission();
        offset.vehicles.followers[0].offset[1] = 35.0;
        ASSERT_TRUE(runner.run_command(command::EditMission{offset, std::nullopt}).ok());
        ASSERT_TRUE(runner.run_command(command::Start{}).ok());
        runner.wait_snapshot(runner.snapshot()->sequence + 3, std::chrono::seconds(10));
        Mission delay = runner.mission();
        delay.channel.delay.model = DelaySpec::Model::constant;
        delay.channel.delay.value = 3.5;
        ASSERT_TRUE(runner.run_command(command::EditMission{delay, std::nullopt}).ok());
        // Bounded by time, not by snapshots: at rtf 0 they come faster than the run ends.
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        while (runner.snapshot()->status == RunStatus::running &&
               std::chrono::steady_clock::now() < deadline) {
            runner.wait_snapshot(runner.snapshot()->sequence, std::chrono::milliseconds(100));
        }
        ASSERT_EQ(runner.snapshot()->status, RunStatus::finished);
    }
    const RecorderStats stats = recorder.finish();
    ASSERT_TRUE(stats.error.empty()) << stats.error;

    const Recording rec(path);
    ASSERT_EQ(rec.missions().size(), 3u);
    EXPECT_EQ(rec.missions()[1].change, MissionChange::edit);
    EXPECT_EQ(rec.missions()[1].t, 20.0);  // 40 samples in: just before the one at t = 20 s
    EXPECT_EQ(rec.missions()[1].mission.vehicles.followers[0].offset[1], 35.0);
    EXPECT_EQ(rec.missions()[2].mission.channel.delay.value, 3.5);
    EXPECT_EQ(rec.missions()[2].revision, 3u);
    ASSERT_NE(rec.file().channel(recording::kMessagesTopic), nullptr);
    EXPECT_EQ(rec.file().verify(), stats.messages);

    const VerifyResult v = verify_recording(rec);
    EXPECT_TRUE(v.ok()) << v.problem
                        << (v.mismatch ? " mismatch at sample " + std::to_string(v.mismatch->sample)
                                       : "");
    EXPECT_EQ(v.samples, rec.size());
    EXPECT_EQ(v.changes, 2u);

    // Without the delay edit, the re-simulation departs from the recording from it on: at the
    // edit's own sample already, since the edit re-times the messages in flight (sim/messages).
    const std::string without = temp_path("live-without-edit.mcap");
    int missions = 0;
    copy_recording(path, without, [&](std::string_view topic, std::string&) {
        return topic != recording::kMissionTopic || ++missions != 3;
    });
    const Recording missing(without);
    const VerifyResult w = verify_recording(missing);
    ASSERT_TRUE(w.mismatch);
    EXPECT_GE(w.mismatch->t, rec.missions()[2].t);
    EXPECT_NE(w.mismatch->recorded, w.mismatch->replayed.value_or(0));
    std::filesystem::remove(path);
    std::filesystem::remove(without);
}

TEST(Record, VerifyNamesTheFirstSampleThatDiffers) {
    const std::string path = temp_path("tamper.mcap");
    {
        Recorder recorder(recording_to(path));
        RunOptions options;
        options.observer = &recorder;
        run_mission(paper_until(10), options);
    }
    const std::string tampered = temp_path("tampered.mcap");
    int samples = 0;
    copy_recording(path, tampered, [&](std::string_view topic, std::string& data) {
        if (topic == recording::kSampleTopic && samples++ == 7) {
            const auto at = data.find("\"hash\":\"") + 8;
            data[at] = data[at] == '0' ? '1' : '0';
        }
        return true;
    });
    const VerifyResult v = verify_recording(Recording(tampered));
    ASSERT_TRUE(v.mismatch);
    EXPECT_EQ(v.mismatch->sample, 7u);
    EXPECT_EQ(v.mismatch->t, 3.5);
    EXPECT_EQ(v.samples, 7u);
    std::filesystem::remove(path);
    std::filesystem::remove(tampered);
}

// A recording whose sample values were changed after the run, with every CRC and index written
// afresh (copy_recording writes a valid file) and the state hashes left as they were: verify
// compares the values themselves, bit for bit, and names the first that differs. One ulp is
// enough.
TEST(Record, VerifyComparesEveryRecordedValueNotOnlyTheStateHash) {
    const std::string path = temp_path("values.mcap");
    {
        Recorder recorder(recording_to(path));
        RunOptions options;
        options.observer = &recorder;
        run_mission(paper_until(10), options);
    }
    const std::string tampered = temp_path("values-tampered.mcap");
    int samples = 0;
    double was = 0;
    copy_recording(path, tampered, [&](std::string_view topic, std::string& data) {
        if (topic == recording::kSampleTopic && samples++ == 7) {
            nlohmann::json j = nlohmann::json::parse(data);
            was = j["followers"][2]["eta"][1].get<double>();
            j["followers"][2]["eta"][1] = std::nextafter(was, 1e300);
            data = j.dump();
        }
        return true;
    });
    const Recording rec(tampered);
    ASSERT_NO_THROW(rec.file().verify());  // a valid MCAP file: only its values are wrong
    const VerifyResult v = verify_recording(rec);
    EXPECT_FALSE(v.ok());
    EXPECT_EQ(v.samples, 7u);
    EXPECT_FALSE(v.mismatch);  // the state hash is the re-simulated one
    ASSERT_TRUE(v.value_mismatch);
    const ValueMismatch& m = *v.value_mismatch;
    EXPECT_EQ(m.sample, 7u);
    EXPECT_EQ(m.t, 3.5);
    EXPECT_EQ(m.quantity, "followers[2].eta[1]");
    EXPECT_EQ(m.vehicle, paper_until(10).vehicles.followers[2].name);
    EXPECT_EQ(m.component, "y");
    EXPECT_EQ(std::stod(m.recorded), std::nextafter(was, 1e300));
    EXPECT_EQ(std::stod(m.replayed), was);

    std::string out;
    EXPECT_EQ(run_shoal("replay " + tampered + " --verify", out), 4) << out;
    EXPECT_NE(out.find("sample 7 (t = 3.5 s"), std::string::npos) << out;
    EXPECT_NE(out.find("followers[2].eta[1]"), std::string::npos) << out;
    EXPECT_EQ(run_shoal("replay " + path + " --verify", out), 0) << out;
    EXPECT_NE(out.find("20 of 20 samples bit-identical"), std::string::npos) << out;

    // The follower's name and its event flag are recorded values too.
    samples = 0;
    copy_recording(path, tampered, [&](std::string_view topic, std::string& data) {
        if (topic == recording::kSampleTopic && samples++ == 12) {
            nlohmann::json j = nlohmann::json::parse(data);
            j["followers"][4]["event"] = !j["followers"][4]["event"].get<bool>();
            data = j.dump();
        }
        return true;
    });
    const VerifyResult e = verify_recording(Recording(tampered));
    ASSERT_TRUE(e.value_mismatch);
    EXPECT_EQ(e.value_mismatch->sample, 12u);
    EXPECT_EQ(e.value_mismatch->quantity, "followers[4].event");
    std::filesystem::remove(path);
    std::filesystem::remove(tampered);
}

// One flipped bit in a later chunk: `shoal replay FILE` (the summary) reads every chunk, so it
// does not call the file fine; it exits 1, as --verify and `shoal snapshot` do on a damaged
// file, naming the chunk and where it lies.
TEST(Record, TheSummaryReadsEveryChunkAndNamesTheFirstDamagedOne) {
    const std::string path = temp_path("summary.mcap");
    {
        RecorderOptions o = recording_to(path);
        o.writer.chunk_size = 64 << 10;  // several chunks in 30 s
        Recorder recorder(o);
        RunOptions options;
        options.observer = &recorder;
        run_mission(paper_until(30), options);
    }
    std::string out;
    ASSERT_EQ(run_shoal("replay " + path, out), 0) << out;
    EXPECT_NE(out.find("checked"), std::string::npos) << out;

    std::vector<mcap::ChunkInfo> chunks;
    {
        const mcap::Reader clean(path);
        chunks = clean.chunks();
    }
    ASSERT_GE(chunks.size(), 4u);
    const mcap::ChunkInfo& late = chunks[chunks.size() - 2];
    const std::string bytes = slurp(path);
    const std::string at = "at byte " + std::to_string(late.offset);
    // A bit of its records (zstd may or may not notice; the CRC does), then a bit of its CRC.
    for (const std::uint64_t where : {late.offset + late.length / 2, late.offset + 9 + 24 + 1}) {
        std::string damaged = bytes;
        damaged[where] = static_cast<char>(damaged[where] ^ 0x10);
        const std::string bad = temp_path("summary-damaged.mcap");
        spit(bad, damaged);
        EXPECT_EQ(run_shoal("replay " + bad, out), 1) << "bit flipped at byte " << where << ":\n"
                                                      << out;
        EXPECT_NE(out.find("chunk " + std::to_string(chunks.size() - 1) + " of " +
                           std::to_string(chunks.size())),
                  std::string::npos)
            << out;
        EXPECT_NE(out.find(at), std::string::npos) << out;
        EXPECT_EQ(run_shoal("replay " + bad + " --verify", out), 1) << out;
        EXPECT_NE(out.find(at), std::string::npos) << out;
        std::filesystem::remove(bad);
    }
    std::filesystem::remove(path);
}

TEST(Record, ResetsAndReplacedMissionsStartNewSegmentsThatVerify) {
    const std::string path = temp_path("segments.mcap");
    Recorder recorder(recording_to(path));
    RunnerOptions options;
    options.observer = &recorder;
    options.rtf = 0.0;
    {
        Runner runner(paper_until(20), options);
        ASSERT_TRUE(runner.run_command(command::Step{true, 10}).ok());
        ASSERT_TRUE(runner.run_command(command::Reset{}).ok());
        ASSERT_TRUE(runner.run_command(command::Step{true, 15}).ok());
        Mission other = paper_until(20);
        other.vehicles.followers[2].offset[0] = -30.0;
        ASSERT_TRUE(runner.run_command(command::ReplaceMission{other, std::nullopt}).ok());
        ASSERT_TRUE(runner.run_command(command::Step{true, 12}).ok());
    }
    recorder.finish();
    const Recording rec(path);
    ASSERT_EQ(rec.missions().size(), 3u);
    EXPECT_EQ(rec.missions()[1].change, MissionChange::reset);
    EXPECT_EQ(rec.missions()[1].t, 5.0);
    EXPECT_EQ(rec.missions()[2].change, MissionChange::replace);
    // Session time never goes back, though every segment's world starts at t = 0.
    for (std::size_t k = 1; k < rec.size(); ++k)
        EXPECT_GT(rec.samples()[k].log_time, rec.samples()[k - 1].log_time);
    EXPECT_EQ(rec.size(), 10u + 15u + 12u);
    const VerifyResult v = verify_recording(rec);
    EXPECT_TRUE(v.ok()) << v.problem;
    EXPECT_EQ(v.samples, rec.size());
    std::filesystem::remove(path);
}

TEST(Record, ADroppingRecorderCountsWhatItDroppedAndWhatItKeptVerifies) {
    const std::string path = temp_path("drop.mcap");
    RecorderOptions o = recording_to(path);
    o.when_full = RecorderOptions::WhenFull::drop;
    o.queue_bytes = 1;  // room for one item at a time
    Recorder recorder(o);
    RunOptions options;
    options.observer = &recorder;
    run_mission(paper_until(20), options);
    const RecorderStats stats = recorder.finish();
    EXPECT_EQ(stats.samples + stats.dropped, 40);
    const Recording rec(path);
    EXPECT_EQ(static_cast<long>(rec.size()), stats.samples);
    EXPECT_EQ(rec.dropped_samples(), stats.dropped);
    EXPECT_TRUE(verify_recording(rec).ok());
    std::filesystem::remove(path);
}

TEST(Record, AnUnwritableFileIsRefusedWithItsReason) {
    try {
        Recorder r(recording_to("/nonexistent-folder/x.mcap"));
        FAIL();
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/x.mcap"), std::string::npos)
            << e.what();
    }
}

TEST(Record, NotAShoalRecordingIsRefused) {
    const std::string path = temp_path("other.mcap");
    {
        mcap::Writer w(path);
        w.add_channel(0, "/other", "json");
        w.close();
    }
    EXPECT_THROW(Recording{path}, std::invalid_argument);
    std::filesystem::remove(path);
}

// kill -9 in the middle of `shoal serve --record`: the file opens up to its last complete
// chunk, `shoal replay` says what was lost, and what is there verifies.
TEST(Record, ARecordingCutByKill9IsRecoveredUpToItsLastCompleteChunk) {
    const std::string path = temp_path("killed.mcap");
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        setpgid(0, 0);
        const int null = ::open("/dev/null", O_WRONLY);
        dup2(null, 1);
        dup2(null, 2);
        execl(SHOAL_BINARY, SHOAL_BINARY, "serve", SHOAL_SOURCE_DIR "/missions/paper.json",
              "--port", "0", "--console", "none", "--rtf", "200", "--record", path.c_str(),
              static_cast<char*>(nullptr));
        _exit(127);
    }
    // Wait (bounded) until several chunks are on disk, then kill without warning.
    bool enough = false;
    for (int k = 0; k < 300 && !enough; ++k) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        std::error_code ec;
        enough = std::filesystem::file_size(path, ec) > 150'000 && !ec;
    }
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(enough) << "the recording did not grow";
    ASSERT_TRUE(WIFSIGNALED(status));

    const Recording rec(path);
    ASSERT_TRUE(rec.recovery());
    EXPECT_LE(rec.recovery()->readable_bytes, rec.recovery()->file_bytes);
    EXPECT_GT(rec.size(), 10u);
    EXPECT_THROW(rec.file().verify(), mcap::FormatError);
    const VerifyResult v = verify_recording(rec);
    EXPECT_TRUE(v.ok()) << v.problem;
    EXPECT_EQ(v.samples, rec.size());

    const std::string command = std::string(SHOAL_BINARY) + " replay " + path + " 2>&1";
    FILE* out = popen(command.c_str(), "r");
    ASSERT_NE(out, nullptr);
    std::string text;
    char buf[512];
    while (fgets(buf, sizeof buf, out)) text += buf;
    EXPECT_EQ(pclose(out), 0) << text;
    EXPECT_NE(text.find("recovered"), std::string::npos) << text;
    EXPECT_NE(text.find("lost"), std::string::npos) << text;
    std::filesystem::remove(path);
}

}  // namespace
}  // namespace shoal
