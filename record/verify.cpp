#include "record/verify.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "sim/live/runner.hpp"
#include "sim/live/sample_series.hpp"

namespace shoal {

namespace {

// What the file holds for a re-simulated value: the recorder writes a non-finite number as null
// (read back as NaN) and -0 as "-0" (read back as 0); every other double round-trips exactly.
double as_recorded(double x) {
    if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
    return x == 0 ? 0.0 : x;
}

bool same_bits(double recorded, double replayed) {
    const double r = as_recorded(replayed);
    if (std::isnan(recorded) || std::isnan(r)) return std::isnan(recorded) && std::isnan(r);
    return std::bit_cast<std::uint64_t>(recorded) == std::bit_cast<std::uint64_t>(r);
}

std::string number_text(double x) {
    if (std::isnan(x)) return "null";
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    return std::string(buf, r.ptr);
}

std::string_view status_text(RunStatus s) {
    return s == RunStatus::running ? "running" : s == RunStatus::finished ? "finished" : "diverged";
}

// The first value of `recorded` that `world`'s sample (the re-simulation's, at the same segment
// and step) does not hold, in the order the file spells them; the followers' names are the
// re-simulated model's.
std::optional<ValueMismatch> first_difference(const recording::Sample& recorded,
                                              const WorldState& world, const Model& model) {
    const SampleRecord &a = recorded.record, &b = world.sample;
    // The text is made only for the value that differs: a sample of 10 000 followers has 560 000.
    auto differs = [](std::string quantity, std::string vehicle, std::string component,
                      std::string was, std::string is) {
        ValueMismatch m;
        m.quantity = std::move(quantity);
        m.vehicle = std::move(vehicle);
        m.component = std::move(component);
        m.recorded = std::move(was);
        m.replayed = std::move(is);
        return std::optional<ValueMismatch>(std::move(m));
    };
    // The first entry of a 5-vector that differs, or -1.
    auto entry = [](const double* x, const double* y) {
        for (int k = 0; k < 5; ++k) {
            if (!same_bits(x[k], y[k])) return k;
        }
        return -1;
    };
    auto vector_differs = [&](const std::string& quantity, const std::string& vehicle,
                              const double* x, const double* y, int k) {
        return differs(quantity + "[" + std::to_string(k) + "]", vehicle, kAxisNames[k],
                       number_text(x[k]), number_text(as_recorded(y[k])));
    };
    if (!same_bits(a.t, b.t)) return differs("t", "", "", number_text(a.t), number_text(b.t));
    if (recorded.status != world.status) {
        return differs("status", "", "", std::string(status_text(recorded.status)),
                       std::string(status_text(world.status)));
    }
    const auto n = b.eta.cols();
    if (a.eta.cols() != n) {
        return differs("followers", "", "", std::to_string(a.eta.cols()) + " followers",
                       std::to_string(n) + " followers");
    }
    const std::pair<const char*, const Vec5 LeaderState::*> leader[] = {
        {"leader.p", &LeaderState::p},
        {"leader.v", &LeaderState::v},
        {"leader.U", &LeaderState::U}};
    for (const auto& [quantity, member] : leader) {
        const double *x = (a.leader.*member).data(), *y = (b.leader.*member).data();
        if (const int k = entry(x, y); k >= 0) return vector_differs(quantity, "leader", x, y, k);
    }
    const auto& followers = model.mission.vehicles.followers;
    const std::string none;
    for (Eigen::Index i = 0; i < n; ++i) {
        const auto col = static_cast<std::size_t>(i);
        const std::string& name = col < followers.size() ? followers[col].name : none;
        auto where = [&] { return "followers[" + std::to_string(i) + "]"; };
        if (col >= recorded.names.size() || recorded.names[col] != name) {
            return differs(where() + ".name", name, "",
                           col < recorded.names.size() ? "'" + recorded.names[col] + "'" : "none",
                           "'" + name + "'");
        }
        if ((a.event[col] != 0) != (b.event[col] != 0)) {
            return differs(where() + ".event", name, "", a.event[col] ? "true" : "false",
                           b.event[col] ? "true" : "false");
        }
        for (const auto& f : recording::kSampleFields) {
            const double *x = (a.*f.member).col(i).data(), *y = (b.*f.member).col(i).data();
            if (const int k = entry(x, y); k >= 0)
                return vector_differs(where() + "." + f.name, name, x, y, k);
        }
    }
    return std::nullopt;
}

// At every sample of the re-simulation, on the runner's thread: (segment, step) -> state_hash,
// and the recorded sample of that segment and step (if there is one) compared value by value,
// until the first that differs. Read once the command that stepped it has answered.
class SampleCollector final : public RunObserver {
  public:
    SampleCollector(const Recording& rec, std::map<std::pair<int, long>, std::size_t> recorded)
        : rec_(rec), recorded_(std::move(recorded)) {}

    void on_mission(MissionChange change, const Mission&, std::uint64_t,
                    const WorldState&) override {
        if (change == MissionChange::replace || change == MissionChange::reset) ++segment_;
    }
    void on_step(const Model& model, const WorldState& w) override {
        if (w.sampled) {
            hashes_[{segment_, w.step}] = state_hash(w);
            if (!difference_ && error_.empty()) compare(model, w);
        }
        if (w.status != RunStatus::running) status_ = w.status;
    }
    std::optional<std::uint64_t> hash(int segment, long step) const {
        const auto it = hashes_.find({segment, step});
        if (it == hashes_.end()) return std::nullopt;
        return it->second;
    }
    RunStatus status() const { return status_; }
    const std::optional<ValueMismatch>& difference() const { return difference_; }
    const std::string& error() const { return error_; }  // a recorded sample that did not read

  private:
    void compare(const Model& model, const WorldState& w) {
        const auto it = recorded_.find({segment_, w.step});
        if (it == recorded_.end()) return;  // a sample the recorder dropped
        try {
            const recording::Sample s = rec_.sample(it->second);
            if (auto d = first_difference(s, w, model)) {
                d->sample = it->second;
                d->t = s.record.t;
                d->step = s.step;
                difference_ = std::move(d);
            }
        } catch (const std::exception& e) {
            // Not thrown through the runner's thread: verify_recording rethrows it.
            error_ = e.what();
        }
    }

    const Recording& rec_;
    const std::map<std::pair<int, long>, std::size_t> recorded_;  // (segment, step) -> sample
    int segment_ = 0;  // bumps at every reset or replaced mission
    std::map<std::pair<int, long>, std::uint64_t> hashes_;
    std::optional<ValueMismatch> difference_;
    std::string error_;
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

VerifyResult verify_recording(const Recording& rec, const std::function<void(double)>& progress,
                              const Mission* as) {
    VerifyResult result;
    const auto& missions = rec.missions();
    if (as != nullptr) {
        // One mission replays one session: a reset or a replaced mission began another.
        for (const auto& change : missions) {
            if (change.change == MissionChange::replace || change.change == MissionChange::reset) {
                result.problem =
                    "the session was " +
                    std::string(change.change == MissionChange::reset ? "reset"
                                                                      : "given a new mission") +
                    " at step " + std::to_string(change.step) +
                    "; a mission replays a session up to its first reset";
                return result;
            }
        }
    }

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
    std::map<std::pair<int, long>, std::size_t> where;  // (segment, step) -> sample
    rec.samples(0, rec.size(), [&](std::size_t k, const recording::Sample& s) {
        recorded[k] = {s.record.t, s.step, s.hash};
        last_step[segment[k]] = std::max(last_step[segment[k]], s.step);
        where.emplace(std::make_pair(segment[k], s.step), k);
    });

    SampleCollector collector(rec, std::move(where));
    RunnerOptions options;
    options.history_length = 1;
    options.rtf = 0.0;
    options.start_paused = true;
    options.observer = &collector;
    Runner runner(as != nullptr ? *as : missions.front().mission, options);

    long step = 0;  // the re-simulated world's step
    auto advance_to = [&](long target) {
        result.problem = step_to(runner, step, target);
        if (progress) progress(double(step) / double(std::max(1L, last_step.back())));
        return result.problem.empty();
    };
    // A mission given in the recording's place holds its edits in its timeline.
    for (std::size_t m = 1; as == nullptr && m < missions.size() && result.problem.empty(); ++m) {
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
    if (!collector.error().empty()) throw std::invalid_argument(collector.error());

    // The first sample whose hash or values differ; the values are compared up to the first
    // that differs, so a difference found is at the first such sample or after a hash's.
    const std::optional<ValueMismatch>& difference = collector.difference();
    for (std::size_t k = 0; k < rec.size(); ++k) {
        const Recorded& s = recorded[k];
        const auto replayed = collector.hash(segment[k], s.step);
        const bool hash_differs = !replayed || *replayed != s.hash;
        const bool values_differ = difference && difference->sample == k;
        if (hash_differs) result.mismatch = HashMismatch{k, s.t, s.step, s.hash, replayed};
        if (values_differ) result.value_mismatch = difference;
        if (hash_differs || values_differ) break;
        ++result.samples;
    }
    if (progress) progress(1.0);
    return result;
}

}  // namespace shoal
