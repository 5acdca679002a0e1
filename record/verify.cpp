#include "record/verify.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "sim/live/runner.hpp"

namespace shoal {

namespace {

// Collects (segment, step) -> state_hash at every sample of the re-simulation, on the runner's
// thread; read once the command that stepped it has answered.
class HashCollector final : public RunObserver {
  public:
    void on_mission(MissionChange change, const Mission&, std::uint64_t,
                    const WorldState&) override {
        if (change == MissionChange::replace || change == MissionChange::reset) ++segment_;
    }
    void on_step(const Model&, const WorldState& w) override {
        if (w.sampled) hashes_[{segment_, w.step}] = state_hash(w);
        if (w.status != RunStatus::running) status_ = w.status;
    }
    std::optional<std::uint64_t> hash(int segment, long step) const {
        const auto it = hashes_.find({segment, step});
        if (it == hashes_.end()) return std::nullopt;
        return it->second;
    }
    RunStatus status() const { return status_; }

  private:
    int segment_ = 0;  // bumps at every reset or replaced mission
    std::map<std::pair<int, long>, std::uint64_t> hashes_;
    RunStatus status_ = RunStatus::running;
};

// Applies one recorded change through the command the live session used.
CommandResult apply_change(Runner& runner, const recording::MissionRevision& change) {
    switch (change.change) {
        case MissionChange::edit:
            return runner.run_command(command::EditMission{change.mission, std::nullopt});
        case MissionChange::replace:
            return runner.run_command(command::ReplaceMission{change.mission, std::nullopt});
        case MissionChange::reset:
            return runner.run_command(command::Reset{});
        case MissionChange::start:
            break;
    }
    CommandResult r;
    r.refusal = RefusalKind::invalid;
    r.message = "a second start";
    return r;
}

std::string refused(const recording::MissionRevision& change, const CommandResult& r) {
    return "the recorded " + std::string(recording::change_name(change.change)) + " at step " +
           std::to_string(change.step) + " was refused: " + (r.path.empty() ? "" : r.path + ": ") +
           r.message;
}

// Steps a paused runner from `step` to `target` (or until its run ends); "" or what refused.
std::string step_to(Runner& runner, long& step, long target) {
    while (step < target && runner.snapshot()->status == RunStatus::running) {
        const long n = std::min(target - step, kMaxStepsPerCommand);
        const CommandResult r = runner.run_command(command::Step{false, n});
        if (!r.ok())
            return "stepping to step " + std::to_string(target) + " was refused: " + r.message;
        step = runner.snapshot()->step;
    }
    return "";
}

}  // namespace

VerifyResult verify_recording(const Recording& rec, const std::function<void(double)>& progress) {
    VerifyResult result;
    const auto& missions = rec.missions();

    // Each recorded sample's segment: how many resets or replacements came before it.
    std::vector<int> segment(rec.size(), 0);
    std::vector<long> last_step;  // per segment: the last recorded sample's step
    {
        std::size_t m = 0;
        int seg = 0;
        last_step.push_back(0);
        for (std::size_t k = 0; k < rec.size(); ++k) {
            while (m + 1 < missions.size() &&
                   missions[m + 1].log_time <= rec.samples()[k].log_time) {
                ++m;
                if (missions[m].change == MissionChange::replace ||
                    missions[m].change == MissionChange::reset) {
                    ++seg;
                    last_step.push_back(0);
                }
            }
            segment[k] = seg;
        }
    }
    struct Recorded {
        double t;
        long step;
        std::uint64_t hash;
    };
    std::vector<Recorded> recorded(rec.size());
    rec.samples(0, rec.size(), [&](std::size_t k, const recording::Sample& s) {
        recorded[k] = {s.record.t, s.step, s.hash};
        last_step[segment[k]] = std::max(last_step[segment[k]], s.step);
    });

    HashCollector collector;
    RunnerOptions options;
    options.history_length = 1;
    options.rtf = 0.0;
    options.start_paused = true;
    options.observer = &collector;
    Runner runner(missions.front().mission, options);

    long step = 0;  // the re-simulated world's step
    auto advance_to = [&](long target) {
        result.problem = step_to(runner, step, target);
        if (progress) progress(double(step) / double(std::max(1L, last_step.back())));
        return result.problem.empty();
    };
    for (std::size_t m = 1; m < missions.size() && result.problem.empty(); ++m) {
        const auto& change = missions[m];
        if (!advance_to(change.step)) break;
        if (step != change.step) {
            result.problem = "the recording changes the mission at step " +
                             std::to_string(change.step) + ", but the re-simulated run " +
                             status_name(collector.status()) + " at step " + std::to_string(step);
            break;
        }
        const CommandResult r = apply_change(runner, change);
        if (!r.ok()) {
            result.problem = refused(change, r);
            break;
        }
        if (change.change != MissionChange::edit) step = 0;
        ++result.changes;
    }
    if (result.problem.empty()) advance_to(last_step.back());

    for (std::size_t k = 0; k < rec.size(); ++k) {
        const Recorded& s = recorded[k];
        const auto replayed = collector.hash(segment[k], s.step);
        if (!replayed || *replayed != s.hash) {
            result.mismatch = HashMismatch{k, s.t, s.step, s.hash, replayed};
            break;
        }
        ++result.samples;
    }
    if (progress) progress(1.0);
    return result;
}

}  // namespace shoal
