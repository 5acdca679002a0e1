#include "record/playback.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sim/live/sample_series.hpp"
#include "sim/report/metrics.hpp"

namespace shoal {

namespace {

using Clock = std::chrono::steady_clock;

// An event's seq: (generation + 1) << 44 | (sample + 1) << 20 | follower, so that seqs grow
// along the recording within a generation and every jump of the cursor starts above them all.
constexpr int kGenerationShift = 44, kSampleShift = 20;
constexpr std::uint64_t kFollowerMask = (std::uint64_t{1} << kSampleShift) - 1;
constexpr std::uint64_t kSampleMask = (std::uint64_t{1} << (kGenerationShift - kSampleShift)) - 1;

std::uint64_t event_seq(std::uint64_t generation, std::size_t sample, int follower) {
    return ((generation + 1) << kGenerationShift) | ((std::uint64_t{sample} + 1) << kSampleShift) |
           static_cast<std::uint64_t>(follower);
}

// Divided, not multiplied by 1e-9: a sample at 59.5 s is at 59.5, not 59.50000000000001.
double seconds(std::uint64_t ns) {
    return static_cast<double>(ns) / 1e9;
}

std::future<CommandResult> answered(CommandResult r) {
    std::promise<CommandResult> p;
    p.set_value(std::move(r));
    return p.get_future();
}

}  // namespace

Playback::Playback(const std::string& path) : rec_(path) {
    if (rec_.size() == 0) throw std::invalid_argument(path + " holds no samples to play");
    if (rec_.size() - 1 > kSampleMask ||
        rec_.missions().front().mission.vehicles.followers.size() > kFollowerMask) {
        throw std::invalid_argument(path + " is too long or too large a fleet to play back");
    }
    derive();
    {
        const std::lock_guard lock(mutex_);
        show(0, true);
    }
    thread_ = std::thread([this] { loop(); });
}

Playback::~Playback() {
    {
        const std::lock_guard lock(mutex_);
        stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
}

// One pass over the samples, chunk by chunk: the history rows, events and metrics that a live
// runner would have accumulated up to each, under the mission revision then in force.
void Playback::derive() {
    const auto& missions = rec_.missions();
    for (const auto& m : missions) models_.push_back(make_model(m.mission));
    derived_.resize(rec_.size());
    std::size_t mission = 0, segment_start = 0;
    std::unique_ptr<MetricsAccumulator> metrics;
    WorldState world;  // what MetricsAccumulator::finish reads: counts, intervals, t, status
    const auto start_segment = [&](std::size_t k) {
        segment_start = k;
        metrics = std::make_unique<MetricsAccumulator>(*models_[mission]);
        world = make_world(*models_[mission]);
    };
    start_segment(0);
    rec_.samples(0, rec_.size(), [&](std::size_t k, const recording::Sample& s) {
        while (mission + 1 < missions.size() && missions[mission + 1].log_time <= s.log_time) {
            ++mission;
            if (missions[mission].change == MissionChange::edit) {
                metrics->rebind(*models_[mission]);
            } else {
                start_segment(k);
            }
        }
        const Model& model = *models_[mission];
        if (s.record.eta.cols() != model.n) {
            throw std::invalid_argument(rec_.path() + ": sample " + std::to_string(k) + " has " +
                                        std::to_string(s.record.eta.cols()) +
                                        " followers, its mission " + std::to_string(model.n));
        }
        Derived& d = derived_[k];
        d.mission = mission;
        d.segment_start = segment_start;
        d.row = history_row(s.record, model.offsets);
        // The trigger's bookkeeping as the sampling stage keeps it (sim/engine/stage_control.cpp).
        for (int i = 0; i < model.n; ++i) {
            if (!s.record.event[static_cast<std::size_t>(i)]) continue;
            d.fired.push_back(i);
            if (world.events[i] > 0) {
                const double interval = s.record.t - world.last_event_time[i];
                world.min_interval[i] = std::min(world.min_interval[i], interval);
                world.sum_interval[i] += interval;
            }
            ++world.events[i];
            world.last_event_time[i] = s.record.t;
        }
        ++world.samples;
        world.t = s.record.t;
        world.step = s.step;
        world.status = s.status;
        d.events = world.events;
        metrics->add(s.record);
        d.metrics = std::make_shared<const RunMetrics>(metrics->finish(world));
    });
}

void Playback::show(std::size_t k, bool jumped) {
    k = std::min(k, rec_.size() - 1);
    if (jumped || k < cursor_) ++generation_;
    if (k != cursor_ || sequence_ == 0) sample_ = rec_.sample(k);
    cursor_ = k;
    publish();
}

void Playback::publish() {
    const Derived& d = derived_[cursor_];
    const recording::MissionRevision& m = rec_.missions()[d.mission];
    const Model& model = *models_[d.mission];
    const SampleRecord& r = sample_.record;
    auto s = std::make_shared<Snapshot>();
    s->revision = m.revision;
    s->sequence = ++sequence_;
    s->mission_name = m.mission.name;
    s->t = r.t;
    s->step = sample_.step;
    s->status = sample_.status;
    if (s->status == RunStatus::diverged) {
        s->divergence = "the recorded run diverged at t = " + std::to_string(r.t) +
                        " s (its reason is on /shoal/divergence)";
    }
    s->paused = !playing_;
    s->rtf = rtf_;
    s->measured_rtf = playing_ ? rtf_ : 0.0;
    for (const auto& f : m.mission.vehicles.followers) s->names.push_back(f.name);
    s->leader = r.leader;
    s->eta = r.eta;
    s->v = r.v;
    s->p_hat = r.p_hat;
    s->v_hat = r.v_hat;
    s->d_hat = r.d_hat;
    s->d_true = r.d_true;
    s->U = r.U_applied;
    s->U_event = r.U_event;
    s->offsets = model.offsets;
    s->formation_error.resize(5, model.n);
    for (int i = 0; i < model.n; ++i)
        s->formation_error.col(i) = formation_error(r.eta, model.offsets, r.leader.p, i);
    s->events = d.events;
    s->samples = static_cast<long>(cursor_ - d.segment_start + 1);
    s->metrics = d.metrics;
    snapshot_ = std::move(s);
    changed_.notify_all();
}

std::future<CommandResult> Playback::submit(Command c) {
    std::unique_lock lock(mutex_);
    const std::uint64_t rev = rec_.missions()[derived_[cursor_].mission].revision;
    CommandResult result{RefusalKind::none, "", "", rev};
    std::visit(
        [&](auto& cmd) {
            using T = std::decay_t<decltype(cmd)>;
            if constexpr (std::is_same_v<T, command::Start>) {
                if (cursor_ + 1 >= rec_.size()) show(0, true);
                playing_ = true;
                play_from_ = seconds(rec_.samples()[cursor_].log_time);
                play_wall_ = Clock::now();
            } else if constexpr (std::is_same_v<T, command::Pause>) {
                playing_ = false;
            } else if constexpr (std::is_same_v<T, command::Step>) {
                if (cmd.count < 1) {
                    result = {RefusalKind::invalid, "count", "must be at least 1", rev};
                    return;
                }
                playing_ = false;
                show(cursor_ + static_cast<std::size_t>(cmd.count), false);
            } else if constexpr (std::is_same_v<T, command::Reset>) {
                playing_ = false;
                show(0, true);
            } else if constexpr (std::is_same_v<T, command::Speed>) {
                if (!valid_real_time_factor(cmd.rtf)) {
                    result = {RefusalKind::invalid, "rtf",
                              "real-time factor must be " + real_time_factor_range(), rev};
                    return;
                }
                rtf_ = cmd.rtf > 0 ? cmd.rtf : kMaxRealTimeFactor;
                play_from_ = seconds(rec_.samples()[cursor_].log_time);
                play_wall_ = Clock::now();
            } else {  // EditMission, ReplaceMission
                result = {RefusalKind::conflict, "", kReplayReadOnly, rev};
            }
        },
        c);
    if (result.ok()) publish();
    lock.unlock();
    changed_.notify_all();
    return answered(std::move(result));
}

// Plays: the cursor follows play_from_ + rtf x (wall time since play_wall_), a sample at a time.
void Playback::loop() {
    std::unique_lock lock(mutex_);
    while (!stop_) {
        if (!playing_) {
            changed_.wait(lock);
            continue;
        }
        const double now =
            play_from_ + rtf_ * std::chrono::duration<double>(Clock::now() - play_wall_).count();
        const std::size_t due = rec_.sample_index_at(recording::to_log_time(now));
        if (due > cursor_) show(due, false);
        if (cursor_ + 1 >= rec_.size()) {
            playing_ = false;
            publish();
            continue;
        }
        const double next = seconds(rec_.samples()[cursor_ + 1].log_time);
        const auto wait = std::chrono::duration<double>((next - now) / rtf_);
        changed_.wait_for(lock, std::chrono::duration_cast<std::chrono::microseconds>(wait) +
                                    std::chrono::microseconds(50));
    }
}

std::shared_ptr<const Snapshot> Playback::snapshot() const {
    const std::lock_guard lock(mutex_);
    return snapshot_;
}

std::shared_ptr<const Snapshot> Playback::wait_snapshot(std::uint64_t sequence,
                                                        std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, timeout, [&] { return snapshot_->sequence > sequence || stop_; });
    return snapshot_;
}

Mission Playback::mission() const {
    const std::lock_guard lock(mutex_);
    return rec_.missions()[derived_[cursor_].mission].mission;
}

std::uint64_t Playback::revision() const {
    const std::lock_guard lock(mutex_);
    return rec_.missions()[derived_[cursor_].mission].revision;
}

std::vector<std::string> Playback::columns(const std::string& series,
                                           const std::vector<int>* followers) const {
    std::vector<std::string> names;
    for (const auto& f : mission().vehicles.followers) names.push_back(f.name);
    return history_columns(series, names, followers);
}

// The rows a live runner would hold at the cursor: its segment's, up to RunnerOptions' default
// history length.
std::vector<HistoryRow> Playback::history(const std::vector<std::string>& series, double since,
                                          const std::vector<int>* followers) const {
    std::size_t first = 0, last = 0;
    {
        const std::lock_guard lock(mutex_);
        last = cursor_;
        first = derived_[cursor_].segment_start;
    }
    const std::size_t kept = RunnerOptions{}.history_length;
    if (last + 1 - first > kept) first = last + 1 - kept;
    const Model& model = *models_[derived_[last].mission];
    const HistorySelection select(series, model.n, followers);
    std::vector<HistoryRow> rows;
    for (std::size_t k = first; k <= last; ++k) {
        if (derived_[k].row.t > since) rows.push_back(select(derived_[k].row));
    }
    return rows;
}

std::vector<TriggerEvent> Playback::events_since(std::uint64_t after, std::size_t limit) const {
    const std::lock_guard lock(mutex_);
    const std::size_t segment_start = derived_[cursor_].segment_start;
    const bool same = (after >> kGenerationShift) == generation_ + 1;
    const std::size_t after_sample = same ? ((after >> kSampleShift) & kSampleMask) : 0;
    const int after_follower = same ? static_cast<int>(after & kFollowerMask) : -1;
    std::vector<TriggerEvent> out;
    const std::size_t first = std::max(segment_start, after_sample > 0 ? after_sample - 1 : 0);
    for (std::size_t k = first; k <= cursor_ && out.size() < limit; ++k) {
        for (const int i : derived_[k].fired) {
            if (k + 1 == after_sample && i <= after_follower) continue;
            if (k + 1 < after_sample) continue;
            if (out.size() == limit) break;
            out.push_back({event_seq(generation_, k, i), derived_[k].row.t, i});
        }
    }
    return out;
}

std::uint64_t Playback::newest_event_seq() const {
    const std::lock_guard lock(mutex_);
    for (std::size_t k = cursor_ + 1; k-- > derived_[cursor_].segment_start;) {
        if (!derived_[k].fired.empty()) return event_seq(generation_, k, derived_[k].fired.back());
    }
    return (generation_ + 1) << kGenerationShift;
}

double Playback::start() const {
    return seconds(rec_.start_time());
}

double Playback::end() const {
    return seconds(rec_.end_time());
}

double Playback::cursor() const {
    return seconds(rec_.samples()[cursor_sample()].log_time);
}

std::size_t Playback::cursor_sample() const {
    const std::lock_guard lock(mutex_);
    return cursor_;
}

void Playback::seek(double session_seconds) {
    {
        const std::lock_guard lock(mutex_);
        show(rec_.sample_index_at(recording::to_log_time(std::max(0.0, session_seconds))), true);
        play_from_ = seconds(rec_.samples()[cursor_].log_time);
        play_wall_ = Clock::now();
    }
    changed_.notify_all();
}

void Playback::step(long count) {
    {
        const std::lock_guard lock(mutex_);
        playing_ = false;
        const long k = std::clamp<long>(static_cast<long>(cursor_) + count, 0,
                                        static_cast<long>(rec_.size()) - 1);
        show(static_cast<std::size_t>(k), count < 0);
    }
    changed_.notify_all();
}

std::vector<TimelineMark> Playback::marks() const {
    std::vector<TimelineMark> out;
    for (const auto& m : rec_.missions()) {
        if (m.change == MissionChange::start) continue;
        char label[160];
        std::snprintf(label, sizeof label, "revision %llu: %s at t = %g s (step %ld)",
                      static_cast<unsigned long long>(m.revision),
                      std::string(recording::change_name(m.change)).c_str(), m.t, m.step);
        out.push_back({seconds(m.log_time), m.revision, label});
    }
    return out;
}

}  // namespace shoal
