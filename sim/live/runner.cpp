#include "sim/live/runner.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "sim/live/live_edit.hpp"
#include "sim/live/sample_series.hpp"
#include "sim/live/world_rebind.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/number_text.hpp"

namespace shoal {

namespace {

using Clock = std::chrono::steady_clock;

constexpr auto kMetricsEvery = std::chrono::milliseconds(250);
CommandResult refused(RefusalKind kind, std::string path, std::string message,
                      std::uint64_t revision) {
    return CommandResult{kind, std::move(path), std::move(message), revision};
}

CommandResult accepted(std::string message, std::uint64_t revision) {
    return CommandResult{RefusalKind::none, "", std::move(message), revision};
}

CommandResult stale_revision(std::uint64_t wanted, std::uint64_t current) {
    return refused(
        RefusalKind::stale, "",
        "the mission is at revision " + std::to_string(current) + ", not " + std::to_string(wanted),
        current);
}

// Integration steps a Step command asks for, or nullopt when that is more than
// kMaxStepsPerCommand (computed without overflow, whatever the count).
std::optional<long> steps_wanted(const command::Step& cmd, long step, long steps_per_sample) {
    if (!cmd.sample)
        return cmd.count <= kMaxStepsPerCommand ? std::optional<long>(cmd.count) : std::nullopt;
    const long first = steps_per_sample - step % steps_per_sample;  // to the next sample
    if (first > kMaxStepsPerCommand ||
        cmd.count - 1 > (kMaxStepsPerCommand - first) / steps_per_sample) {
        return std::nullopt;
    }
    return first + (cmd.count - 1) * steps_per_sample;
}

}  // namespace

SeriesFrame snapshot_frame(const Snapshot& s) {
    SeriesFrame f;
    f.leader = &s.leader;
    f.offsets = &s.offsets;
    f.eta = &s.eta;
    f.v = &s.v;
    f.p_hat = &s.p_hat;
    f.v_hat = &s.v_hat;
    f.d = &s.d_true;
    f.d_hat = &s.d_hat;
    f.U = &s.U;
    f.U_event = &s.U_event;
    return f;
}

Runner::Runner(const Mission& mission, RunnerOptions options) : options_(options) {
    if (!valid_real_time_factor(options.rtf)) {
        throw std::invalid_argument("rtf must be " + real_time_factor_range() + ", got " +
                                    format_number(options.rtf));
    }
    validate_mission(mission);
    mission_ = mission;
    paused_ = options.start_paused;
    pacer_.set_rtf(options.rtf, 0.0, Clock::now());
    load(mission, false);
    publish_timeline();
    if (options_.persist) options_.persist(mission_, revision_);
    notify(MissionChange::start, revision_);
    publish();
    thread_ = std::thread([this] { loop(); });
}

Runner::~Runner() {
    {
        const std::lock_guard<std::mutex> lock(queue_mutex_);
        stop_ = true;
    }
    queue_cv_.notify_all();
    thread_.join();
    // Commands still queued are answered, so no caller waits forever.
    for (auto& p : queue_)
        p.done.set_value(refused(RefusalKind::stopped, "", "the runner stopped", revision_));
}

std::future<CommandResult> Runner::submit(Command c) {
    Pending p{std::move(c), {}};
    auto future = p.done.get_future();
    {
        const std::lock_guard<std::mutex> lock(queue_mutex_);
        if (stop_) {
            p.done.set_value(refused(RefusalKind::stopped, "", "the runner stopped", revision()));
            return future;
        }
        queue_.push_back(std::move(p));
    }
    queue_cv_.notify_all();
    return future;
}

std::shared_ptr<const Snapshot> Runner::snapshot() const {
    const std::lock_guard<std::mutex> lock(snapshot_mutex_);
    return snapshot_;
}

std::shared_ptr<const Snapshot> Runner::wait_snapshot(std::uint64_t sequence,
                                                      std::chrono::milliseconds timeout) const {
    std::unique_lock<std::mutex> lock(snapshot_mutex_);
    snapshot_cv_.wait_for(lock, timeout, [&] { return snapshot_->sequence > sequence; });
    return snapshot_;
}

Mission Runner::mission() const {
    const std::lock_guard<std::mutex> lock(mission_mutex_);
    return mission_;
}

std::uint64_t Runner::revision() const {
    const std::lock_guard<std::mutex> lock(mission_mutex_);
    return revision_;
}

std::vector<TimelineEntry> Runner::timeline() const {
    const std::lock_guard<std::mutex> lock(mission_mutex_);
    return timeline_view_;
}

Mission Runner::session_mission() const {
    const std::lock_guard<std::mutex> lock(mission_mutex_);
    return session_view_;
}

void Runner::publish_timeline() {
    const auto& plan = player_->plan();
    std::vector<TimelineEntry> view;
    Mission session = session_start_;
    session.timeline.clear();
    std::size_t r = 0;
    for (std::size_t k = 0; k <= plan.size(); ++k) {
        for (; r < received_.size() && received_[r].after_applied == k; ++r) {
            TimelineAction edit = received_[r].action;
            // Due in the same step as the planned action after it, and in this order.
            if (k < plan.size()) edit.at = std::min(edit.at, plan[k].at);
            session.timeline.push_back(edit);
            view.push_back({received_[r].action, std::nullopt, true, received_[r].action.at,
                            received_[r].revision});
        }
        if (k == plan.size()) break;
        session.timeline.push_back(plan[k]);
        TimelineEntry e{plan[k], k, k < player_->applied_count(), 0.0, 0};
        if (e.applied) {
            e.applied_t = player_->applied()[k].t;
            e.revision = applied_revisions_[k];
        }
        view.push_back(std::move(e));
    }
    const std::lock_guard<std::mutex> lock(mission_mutex_);
    timeline_view_ = std::move(view);
    session_view_ = std::move(session);
}

std::vector<std::string> Runner::columns(const std::string& series,
                                         const std::vector<int>* followers) const {
    std::vector<std::string> names;
    {
        const std::lock_guard<std::mutex> lock(history_mutex_);
        names = history_names_;
    }
    return history_columns(series, names, followers);
}

std::vector<HistoryRow> Runner::history(const std::vector<std::string>& series, double since,
                                        const std::vector<int>* followers) const {
    const std::lock_guard<std::mutex> lock(history_mutex_);
    const HistorySelection select(series, static_cast<Eigen::Index>(history_names_.size()),
                                  followers);
    std::vector<HistoryRow> rows;
    for (const auto& row : history_) {
        if (row.t > since) rows.push_back(select(row));
    }
    return rows;
}

std::uint64_t Runner::newest_event_seq() const {
    const std::lock_guard<std::mutex> lock(history_mutex_);
    return event_seq_;
}

std::vector<TriggerEvent> Runner::events_since(std::uint64_t after, std::size_t limit) const {
    const std::lock_guard<std::mutex> lock(history_mutex_);
    std::vector<TriggerEvent> out;
    for (const auto& e : events_) {
        if (e.seq > after && out.size() < limit) out.push_back(e);
    }
    return out;
}

void Runner::load(const Mission& m, bool keep_world) {
    if (!keep_world) {
        auto model = make_model(m, options_.threads);
        // Everything new is made before anything old is let go, so that a mission too large for
        // the memory left (std::bad_alloc, refused by apply) leaves the run as it was.
        WorldState world = make_world(*model);
        auto metrics = std::make_unique<MetricsAccumulator>(*model);
        auto player = std::make_unique<TimelinePlayer>(m.timeline);
        std::vector<std::string> names;
        names.reserve(m.vehicles.followers.size());
        for (const auto& f : m.vehicles.followers) names.push_back(f.name);
        world_ = std::move(world);
        metrics_ = std::move(metrics);
        player_ = std::move(player);
        session_start_ = m;
        received_.clear();
        applied_revisions_.clear();
        model_ = std::move(model);
        const std::lock_guard<std::mutex> lock(history_mutex_);
        history_.clear();
        events_.clear();
        history_names_.swap(names);
    } else {
        // The metrics compare the new model with the old one, which lives until then.
        std::unique_ptr<Model> next = rebind_to_mission(*model_, m, options_.threads, world_);
        metrics_->rebind(*next);
        model_ = std::move(next);
    }
    metrics_snapshot_.reset();
}

CommandResult Runner::apply(Command& c) {
    return std::visit([&](auto& cmd) { return apply_command(cmd, revision()); }, c);
}

CommandResult Runner::apply_command(command::Start&, std::uint64_t rev) {
    paused_ = false;
    pacer_.reset(world_.t, Clock::now());
    rate_wall_ = Clock::now();
    rate_sim_ = world_.t;
    return accepted("", rev);
}

CommandResult Runner::apply_command(command::Pause&, std::uint64_t rev) {
    paused_ = true;
    return accepted("", rev);
}

CommandResult Runner::apply_command(command::Step& cmd, std::uint64_t rev) {
    if (world_.status != RunStatus::running) {
        return refused(RefusalKind::conflict, "",
                       "the run has " + status_name(world_.status) + "; reset it first", rev);
    }
    if (cmd.count < 1) return refused(RefusalKind::invalid, "count", "must be at least 1", rev);
    const std::optional<long> steps = steps_wanted(cmd, world_.step, model_->steps_per_sample);
    if (!steps) {
        return refused(RefusalKind::invalid, "count",
                       std::to_string(cmd.count) + (cmd.sample ? " samples" : " steps") +
                           " is more than " + std::to_string(kMaxStepsPerCommand) +
                           " integration steps at once",
                       rev);
    }
    paused_ = true;
    advance(*steps);
    return accepted("", rev);
}

CommandResult Runner::apply_command(command::Reset&, std::uint64_t rev) {
    paused_ = true;
    // A run with a timeline starts its session again (the edits replayed at their times);
    // one without starts the current mission again.
    load(player_->plan().empty() && received_.empty() ? model_->mission : session_mission(), false);
    publish_timeline();
    notify(MissionChange::reset, rev);
    return accepted("", rev);
}

CommandResult Runner::apply_command(command::Speed& cmd, std::uint64_t rev) {
    if (!valid_real_time_factor(cmd.rtf)) {
        return refused(RefusalKind::invalid, "rtf",
                       "real-time factor must be " + real_time_factor_range(), rev);
    }
    pacer_.set_rtf(cmd.rtf, world_.t, Clock::now());
    return accepted("", rev);
}

CommandResult Runner::apply_command(command::ReplaceMission& cmd, std::uint64_t rev) {
    if (cmd.if_revision && *cmd.if_revision != rev) return stale_revision(*cmd.if_revision, rev);
    if (const auto refusal = load_validated(cmd.mission, false, rev)) return *refusal;
    paused_ = true;
    return accept_mission(cmd.mission, MissionChange::replace,
                          "mission replaced; the world is reset");
}

CommandResult Runner::apply_command(command::EditMission& cmd, std::uint64_t rev) {
    if (cmd.if_revision && *cmd.if_revision != rev) return stale_revision(*cmd.if_revision, rev);
    // What the timeline has done stays done: its links down and lost followers are the run's,
    // not the document's.
    cmd.mission.effects = model_->mission.effects;
    if (const auto why = live_edit_refusal(model_->mission, cmd.mission))
        return refused(RefusalKind::invalid, why->path, why->reason, rev);
    if (const auto why =
            applied_actions_changed(player_->applied_count(), model_->mission, cmd.mission)) {
        return refused(RefusalKind::invalid, why->path, why->reason, rev);
    }
    const nlohmann::json changed = changed_sections(model_->mission, cmd.mission);
    if (const auto refusal = load_validated(cmd.mission, true, rev)) return *refusal;
    player_->replan(cmd.mission.timeline);
    // The edit, as the action that repeats it: a session saved as a mission replays it here.
    if (!changed.empty()) {
        TimelineAction a;
        a.at = world_.t;
        a.action = ActionKind::edit;
        a.patch = changed.dump();
        received_.push_back({player_->applied_count(), std::move(a)});
    }
    return accept_mission(cmd.mission, MissionChange::edit, "applied between two steps");
}

// Validates and loads `m`; the refusal when it is invalid or does not fit in memory (the run is
// left as it was: load builds the new world before it lets the old one go).
std::optional<CommandResult> Runner::load_validated(const Mission& m, bool keep_world,
                                                    std::uint64_t rev) {
    try {
        validate_mission(m);
        load(m, keep_world);
    } catch (const MissionError& e) {
        return refused(RefusalKind::invalid, e.path(), e.reason(), rev);
    } catch (const std::bad_alloc&) {
        return refused(RefusalKind::failed, "",
                       "not enough memory for this mission; the run is unchanged", rev);
    }
    return std::nullopt;
}

CommandResult Runner::accept_mission(const Mission& m, MissionChange change, std::string message) {
    std::uint64_t revision = 0;
    {
        const std::lock_guard<std::mutex> lock(mission_mutex_);
        mission_ = m;
        revision = ++revision_;
    }
    if (change == MissionChange::edit && !received_.empty() && received_.back().revision == 0) {
        received_.back().revision = revision;
    }
    publish_timeline();
    // With a timeline, the session as a mission: resuming from it replays every action and
    // edit at its time. Without one, the mission as edited, as a resumed run starts from it.
    if (options_.persist) {
        try {
            options_.persist(player_->plan().empty() ? m : session_mission(), revision);
        } catch (const std::exception& e) {
            message += std::string("; not saved: ") + e.what();
        }
    }
    notify(change, revision);
    return accepted(std::move(message), revision);
}

void Runner::notify(MissionChange change, std::uint64_t revision) {
    if (options_.observer) options_.observer->on_mission(change, model_->mission, revision, world_);
}

void Runner::advance(long steps) {
    for (long k = 0; k < steps && world_.status == RunStatus::running; ++k) {
        if (player_->due(world_.t)) {
            play_timeline();
            if (world_.status != RunStatus::running) break;
        }
        step(*model_, world_);
        if (options_.observer) options_.observer->on_step(*model_, world_);
        if (world_.sampled) record_sample();
    }
}

void Runner::play_timeline() {
    Mission running = model_->mission;
    const std::size_t before = player_->applied_count();
    if (!player_->advance(running, world_.t)) return;
    std::unique_ptr<Model> next = rebind_to_mission(*model_, running, options_.threads, world_);
    metrics_->rebind(*next);
    model_ = std::move(next);
    metrics_->on_actions(player_->applied(), before);
    if (player_->applied_count() == before) return;  // a blend moving on
    // An action taken: the mission readers see, at a revision of its own.
    std::uint64_t revision = 0;
    {
        const std::lock_guard<std::mutex> lock(mission_mutex_);
        mission_ = running;
        revision = ++revision_;
    }
    for (std::size_t k = before; k < player_->applied_count(); ++k) {
        applied_revisions_.push_back(revision);
    }
    publish_timeline();
}

void Runner::record_sample() {
    const SampleRecord& r = world_.sample;
    metrics_->add(r);
    const int n = model_->n;
    HistoryRow row = history_row(r, model_->offsets);

    const std::lock_guard<std::mutex> lock(history_mutex_);
    // The memory budget bounds the rows of a big fleet (10 000 followers: about 5 MB a row).
    const std::size_t row_bytes = std::max<std::size_t>(1, row.values.size() * sizeof(double));
    const std::size_t kept = std::clamp<std::size_t>(
        kMaxHistoryBytes / row_bytes, 2, std::max<std::size_t>(2, options_.history_length));
    history_.push_back(std::move(row));
    while (history_.size() > kept) history_.pop_front();
    for (int i = 0; i < n; ++i) {
        if (!r.event[i]) continue;
        events_.push_back({++event_seq_, r.t, i});
        if (events_.size() > kMaxEventsKept) events_.pop_front();
    }
}

void Runner::publish() {
    const auto now = Clock::now();
    if (!metrics_snapshot_ || paused_ || world_.status != RunStatus::running ||
        now - last_metrics_ >= kMetricsEvery) {
        metrics_snapshot_ = std::make_shared<const RunMetrics>(metrics_->finish(world_));
        last_metrics_ = now;
    }
    const double wall = std::chrono::duration<double>(now - rate_wall_).count();
    if (paused_ || world_.status != RunStatus::running) {
        measured_rtf_ = 0.0;
    } else if (wall >= 1.0) {
        measured_rtf_ = (world_.t - rate_sim_) / wall;
        rate_wall_ = now;
        rate_sim_ = world_.t;
    }
    auto s = std::make_shared<Snapshot>();
    const int n = model_->n;
    s->revision = revision();
    s->mission_name = model_->mission.name;
    s->t = world_.t;
    s->step = world_.step;
    s->status = world_.status;
    if (world_.status == RunStatus::diverged) s->divergence = world_.divergence.describe(*model_);
    s->paused = paused_;
    s->rtf = pacer_.rtf();
    s->measured_rtf = measured_rtf_;
    for (const auto& f : model_->mission.vehicles.followers) s->names.push_back(f.name);
    s->leader = model_->sw.leader->at(world_.t);
    s->eta = world_.eta;
    s->v = earth_velocities(world_.eta, world_.nu);
    s->p_hat = world_.p_hat;
    s->v_hat = world_.v_hat;
    s->d_hat = Eigen::Map<const Mat5X>(world_.d_hat.data(), 5, n);
    s->d_true = world_.d_true;
    s->U = world_.U_applied;
    s->U_event = world_.U_event;
    s->offsets = model_->offsets;
    s->formation_error.resize(5, n);
    for (int i = 0; i < n; ++i)
        s->formation_error.col(i) = formation_error(world_.eta, model_->offsets, s->leader.p, i);
    s->events = world_.events;
    s->samples = world_.samples;
    s->metrics = metrics_snapshot_;
    {
        const std::lock_guard<std::mutex> lock(snapshot_mutex_);
        s->sequence = ++sequence_;
        snapshot_ = std::move(s);
    }
    snapshot_cv_.notify_all();
}

void Runner::loop() {
    for (;;) {
        std::deque<Pending> batch;
        {
            std::unique_lock<std::mutex> lock(queue_mutex_);
            const bool running = !paused_ && world_.status == RunStatus::running;
            if (!running) {
                queue_cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
            } else if (queue_.empty() && pacer_.rtf() > 0.0 &&
                       pacer_.steps_due(world_.t, model_->h, Clock::now(), 1) == 0) {
                // Paced and ahead of the wall clock: sleep until the next step is due, or a
                // command.
                const auto wait = std::chrono::duration<double>(model_->h / pacer_.rtf());
                queue_cv_.wait_for(lock,
                                   std::chrono::duration_cast<std::chrono::microseconds>(wait));
            }
            if (stop_) return;
            batch.swap(queue_);
        }
        // Results go out after the snapshot that shows them, so a caller's next read sees its edit.
        std::vector<CommandResult> results;
        for (auto& p : batch) results.push_back(apply(p.command));
        if (!batch.empty()) publish();
        for (std::size_t k = 0; k < batch.size(); ++k)
            batch[k].done.set_value(std::move(results[k]));

        if (paused_ || world_.status != RunStatus::running) continue;
        const long chunk = std::max(1L, options_.publish_every);
        const auto now = Clock::now();
        long due = pacer_.steps_due(world_.t, model_->h, now, 100 * chunk);
        if (pacer_.rtf() > 0.0 && due == 100 * chunk) {
            pacer_.reset(world_.t, now);  // fell far behind (a loaded machine): drop the backlog
        }
        if (due == 0) continue;
        while (due > 0 && world_.status == RunStatus::running) {
            const long n = std::min(due, chunk);
            advance(n);
            due -= n;
            publish();
            const std::lock_guard<std::mutex> lock(queue_mutex_);
            if (!queue_.empty() || stop_) break;  // commands go between two steps, promptly
        }
    }
}

}  // namespace shoal
