#include "foxglove/bridge.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "record/json_out.hpp"
#include "sim/engine/model.hpp"
#include "sim/live/command.hpp"
#include "sim/mission/mission_json.hpp"

namespace shoal {

namespace {

using Clock = std::chrono::steady_clock;
using foxglove::StatusLevel;
constexpr const char* kLogName = "shoal";
constexpr std::size_t kMaxQueuedLogs = 256;  // beyond, the oldest lines are dropped

std::string log_json(double session, int level, const std::string& message) {
    JsonOut out;
    recording::encode_log(out, session, level, kLogName, message);
    return std::move(out.text());
}

std::string seconds(double t) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", t);
    return buf;
}

}  // namespace

FoxgloveBridge::FoxgloveBridge(FoxgloveOptions options)
    : options_(std::move(options)), channels_(foxglove::recording_channels()) {
    if (!(options_.rate > 0 && options_.rate <= 1000))
        throw std::invalid_argument("--foxglove: the publish rate must be in (0, 1000] per second");
    for (const foxglove::Channel& c : channels_) {
        if (c.topic == recording::kMissionTopic) ch_mission_ = c.id;
        if (c.topic == recording::kSampleTopic) ch_sample_ = c.id;
        if (c.topic == recording::kDivergenceTopic) ch_divergence_ = c.id;
        if (c.topic == recording::kLogTopic) ch_log_ = c.id;
        if (c.topic == recording::kTransformsTopic) ch_tf_ = c.id;
        if (c.topic == recording::kSceneTopic) ch_scene_ = c.id;
    }
    WebSocketHandlers handlers;
    handlers.open = [this](std::uint64_t c) { opened(c); };
    handlers.text = [this](std::uint64_t c, const std::string& text) { request(c, text); };
    handlers.close = [this](std::uint64_t c) {
        const std::lock_guard lock(mutex_);
        const auto it = clients_.find(c);
        if (it == clients_.end()) return;
        for (const auto& [id, channel] : it->second.subscriptions) {
            --subscribers_;
            if (channel == ch_sample_) --sample_subscribers_;
        }
        clients_.erase(it);
    };
    server_ = std::make_unique<WebSocketServer>(options_.host, options_.port,
                                                std::string(foxglove::kSubprotocol), handlers);
    sender_ = std::thread([this] { sender_loop(); });
}

FoxgloveBridge::~FoxgloveBridge() {
    {
        const std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    sender_.join();
    detach();
    server_.reset();  // closes the connections and joins the server's thread
}

void FoxgloveBridge::attach(RunSource& runner) {
    runner_ = &runner;
}

void FoxgloveBridge::detach() {
    runner_ = nullptr;
}

FoxgloveStats FoxgloveBridge::stats() const {
    const std::lock_guard lock(mutex_);
    FoxgloveStats s = stats_;
    s.clients = static_cast<int>(clients_.size());
    return s;
}

// ---- the simulation thread ----

void FoxgloveBridge::on_mission(MissionChange change, const Mission& mission,
                                std::uint64_t revision, const WorldState& world) {
    // Session time as the recorder keeps it (record/channels.hpp): it never goes back.
    const bool starts_over = change == MissionChange::replace || change == MissionChange::reset;
    if (starts_over) {
        segment_base_ = session_now_ + mission.sampling.period;
        ended_ = false;
    }
    session_now_ = segment_base_ + world.t;
    layout_due_ = true;
    JsonOut out;
    recording::encode_mission(out, change, mission, revision, world.t, world.step);
    const std::string line = "mission " + std::string(recording::change_name(change)) +
                             ": revision " + std::to_string(revision) +
                             " at t = " + seconds(world.t) + " s";
    {
        const std::lock_guard lock(mutex_);
        mission_text_ = std::move(out.text());
        mission_session_ = session_now_;
        mission_ready_ = true;
        lines_.push_back({ch_log_, session_now_, log_json(session_now_, recording::kInfo, line)});
        while (lines_.size() > kMaxQueuedLogs) lines_.pop_front();
    }
    wake_.notify_one();
}

void FoxgloveBridge::on_step(const Model& model, const WorldState& world) {
    session_now_ = segment_base_ + world.t;
    if (layout_due_) {
        layout_due_ = false;
        recording::Layout layout = recording::make_layout(model);
        {
            const std::lock_guard lock(mutex_);
            layout_ = std::move(layout);
            layout_session_ = session_now_;
            layout_ready_ = true;
        }
        wake_.notify_one();
    }
    if (world.status != RunStatus::running && !ended_) {
        ended_ = true;
        std::string line = "finished at t = " + seconds(world.t) + " s";
        std::string divergence;
        if (world.status == RunStatus::diverged) {
            const std::string description = world.divergence.describe(model);
            JsonOut out;
            std::vector<std::string> names;
            for (const auto& f : model.mission.vehicles.followers) names.push_back(f.name);
            recording::encode_divergence(out, description, world.divergence, world.step, names);
            divergence = std::move(out.text());
            line = "diverged: " + description;
        }
        {
            const std::lock_guard lock(mutex_);
            const int level = divergence.empty() ? recording::kInfo : recording::kError;
            lines_.push_back({ch_log_, session_now_, log_json(session_now_, level, line)});
            if (!divergence.empty())
                lines_.push_back({ch_divergence_, session_now_, std::move(divergence)});
        }
        wake_.notify_one();
    }
    // Nothing more unless someone listens and the publish schedule is due. The schedule keeps
    // its own beat (not "a period after the last copy"), so that samples arriving a little more
    // often than the rate are sent at the rate, not at every second one.
    if (!world.sampled || subscribers_.load(std::memory_order_relaxed) == 0) return;
    const auto now = Clock::now();
    if (now < next_copy_) return;
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(1.0 / options_.rate));
    next_copy_ = std::max(next_copy_ + period, now - period);
    const std::uint64_t hash =
        sample_subscribers_.load(std::memory_order_relaxed) > 0 ? state_hash(world) : 0;
    {
        const std::lock_guard lock(mutex_);
        sample_ = world.sample;  // into the buffers of the last copy: no allocation
        sample_step_ = world.step;
        sample_hash_ = hash;
        sample_status_ = world.status;
        sample_session_ = segment_base_ + world.sample.t;
        sample_ready_ = true;
    }
    wake_.notify_one();
}

// ---- the server's thread: requests ----

void FoxgloveBridge::opened(std::uint64_t connection) {
    {
        const std::lock_guard lock(mutex_);
        clients_[connection];
    }
    server_->send_text(connection,
                       foxglove::server_info(std::to_string(
                           std::chrono::system_clock::now().time_since_epoch().count())));
    server_->send_text(connection, foxglove::advertise(channels_));
}

void FoxgloveBridge::request(std::uint64_t connection, const std::string& text) {
    foxglove::ClientRequest req;
    try {
        req = foxglove::parse_request(text);
    } catch (const foxglove::ProtocolError& e) {
        server_->send_text(
            connection,
            foxglove::status(StatusLevel::error, std::string("request refused: ") + e.what()));
        return;
    }
    if (const auto* s = std::get_if<foxglove::Subscribe>(&req)) {
        std::string unknown;
        {
            const std::lock_guard lock(mutex_);
            Client& c = clients_[connection];
            for (const auto& [id, channel] : s->subscriptions) {
                if (channel == 0 || channel > channels_.size()) {
                    unknown += (unknown.empty() ? "" : ", ") + std::to_string(channel);
                    continue;
                }
                if (!c.subscriptions.emplace(id, channel).second) continue;
                ++subscribers_;
                if (channel == ch_sample_) ++sample_subscribers_;
                c.needs_scene = c.needs_scene || channel == ch_scene_;
                c.needs_mission = c.needs_mission || channel == ch_mission_;
            }
        }
        if (!unknown.empty()) {
            server_->send_text(connection,
                               foxglove::status(StatusLevel::warning,
                                                "no channel " + unknown + ": not subscribed"));
        }
        wake_.notify_one();
    } else if (const auto* u = std::get_if<foxglove::Unsubscribe>(&req)) {
        const std::lock_guard lock(mutex_);
        Client& c = clients_[connection];
        for (const std::uint32_t id : u->subscriptions) {
            const auto it = c.subscriptions.find(id);
            if (it == c.subscriptions.end()) continue;
            --subscribers_;
            if (it->second == ch_sample_) --sample_subscribers_;
            c.subscriptions.erase(it);
        }
    } else if (const auto* g = std::get_if<foxglove::GetParameters>(&req)) {
        RunSource* runner = runner_;
        if (runner == nullptr) {
            server_->send_text(connection,
                               foxglove::status(StatusLevel::error, "the run is not ready yet"));
            return;
        }
        server_->send_text(connection, foxglove::parameter_values(
                                           live_parameters(runner->mission(), g->names), g->id));
    } else if (const auto* p = std::get_if<foxglove::SetParameters>(&req)) {
        set_parameters(connection, *p);
    } else {
        server_->send_text(
            connection,
            foxglove::status(StatusLevel::warning,
                             "shoal serves subscribe, unsubscribe, getParameters and "
                             "setParameters; '" +
                                 std::get<foxglove::OtherRequest>(req).op + "' is not served"));
    }
}

// A live edit like any other: the parameters set on the runner's mission, validate_mission, then
// the runner's EditMission at the revision it was read at. A refusal is a status message with
// the reason; either way the client hears the parameters' values as they now are.
void FoxgloveBridge::set_parameters(std::uint64_t connection, const foxglove::SetParameters& set) {
    RunSource* runner = runner_;
    if (runner == nullptr) {
        server_->send_text(connection,
                           foxglove::status(StatusLevel::error, "the run is not ready yet"));
        return;
    }
    std::vector<std::string> names;
    for (const LiveParameter& p : set.parameters) names.push_back(p.name);
    const std::uint64_t revision = runner->revision();
    std::string refusal;
    try {
        const Mission edited = with_parameters(runner->mission(), set.parameters);
        validate_mission(edited);
        const CommandResult result = runner->run_command(command::EditMission{edited, revision});
        if (!result.ok()) {
            refusal = (result.path.empty() ? "" : result.path + ": ") + result.message;
        } else {
            server_->send_text(
                connection,
                foxglove::status(StatusLevel::info, "setParameters applied: mission revision " +
                                                        std::to_string(result.revision)));
        }
    } catch (const ParameterError& e) {
        refusal = e.what();
    } catch (const MissionError& e) {
        refusal = e.what();
    }
    if (!refusal.empty()) {
        server_->send_text(
            connection, foxglove::status(StatusLevel::error, "setParameters refused: " + refusal));
    }
    server_->send_text(
        connection, foxglove::parameter_values(live_parameters(runner->mission(), names), set.id));
}

// ---- the sender thread ----

void FoxgloveBridge::publish(std::uint32_t channel, std::uint64_t log_time,
                             const std::string& payload, bool skippable) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> to;  // (connection, subscription)
    {
        const std::lock_guard lock(mutex_);
        for (const auto& [connection, c] : clients_) {
            for (const auto& [id, ch] : c.subscriptions)
                if (ch == channel) to.emplace_back(connection, id);
        }
    }
    for (const auto& [connection, id] : to) {
        if (skippable && server_->buffered(connection) > options_.max_buffered) {
            const std::lock_guard lock(mutex_);
            ++stats_.samples_skipped;
            continue;
        }
        const std::string frame = foxglove::message_data(id, log_time, payload);
        if (server_->send_binary(connection, frame)) {
            const std::lock_guard lock(mutex_);
            stats_.bytes_sent += frame.size();
        }
    }
}

void FoxgloveBridge::sender_loop() {
    JsonOut json;
    recording::Layout layout;  // the sender's copy: sample encoders name followers by it
    bool have_layout = false;
    double layout_session = 0;
    std::string mission;
    double mission_session = 0;
    SampleRecord sample;
    for (;;) {
        bool send_layout = false, send_mission = false, send_sample = false;
        std::vector<std::uint64_t> owed_scene, owed_mission;
        std::deque<Line> lines;
        long step = 0;
        std::uint64_t hash = 0;
        RunStatus status = RunStatus::running;
        double session = 0;
        {
            std::unique_lock lock(mutex_);
            const auto owed = [&] {
                for (const auto& [connection, c] : clients_)
                    if (c.needs_scene || c.needs_mission) return true;
                return false;
            };
            wake_.wait(lock, [&] {
                return stopping_ || sample_ready_ || layout_ready_ || mission_ready_ ||
                       !lines_.empty() || owed();
            });
            if (stopping_) return;
            if (layout_ready_) {
                layout = layout_, layout_session = layout_session_;
                have_layout = send_layout = true;
                layout_ready_ = false;
            }
            if (mission_ready_) {
                mission = mission_text_, mission_session = mission_session_;
                send_mission = true;
                mission_ready_ = false;
            }
            if (sample_ready_) {
                std::swap(sample, sample_);
                step = sample_step_, hash = sample_hash_, status = sample_status_;
                session = sample_session_;
                send_sample = true;
                sample_ready_ = false;
            }
            lines.swap(lines_);
            for (auto& [connection, c] : clients_) {
                if (c.needs_scene && have_layout) owed_scene.push_back(connection);
                if (c.needs_mission && !mission.empty()) owed_mission.push_back(connection);
                c.needs_scene = c.needs_scene && !have_layout;
                c.needs_mission = c.needs_mission && mission.empty();
            }
        }
        // What a new subscriber is owed: the scene's entities and the mission in force (both are
        // sent only when they change).
        const auto owe = [&](const std::vector<std::uint64_t>& connections, std::uint32_t channel,
                             double at, const std::string& payload) {
            for (const std::uint64_t connection : connections) {
                std::vector<std::uint32_t> ids;
                {
                    const std::lock_guard lock(mutex_);
                    const auto it = clients_.find(connection);
                    if (it == clients_.end()) continue;
                    for (const auto& [id, ch] : it->second.subscriptions)
                        if (ch == channel) ids.push_back(id);
                }
                for (const std::uint32_t id : ids) {
                    server_->send_binary(connection, foxglove::message_data(
                                                         id, recording::to_log_time(at), payload));
                }
            }
        };
        if (send_layout || !owed_scene.empty()) {
            json.clear();
            recording::encode_scene_entities(json, layout_session, layout);
            if (send_layout)
                publish(ch_scene_, recording::to_log_time(layout_session), json.text(), false);
            else
                owe(owed_scene, ch_scene_, layout_session, json.text());
        }
        if (send_mission)
            publish(ch_mission_, recording::to_log_time(mission_session), mission, false);
        else if (!owed_mission.empty())
            owe(owed_mission, ch_mission_, mission_session, mission);
        for (const Line& l : lines)
            publish(l.channel, recording::to_log_time(l.session), l.json, false);
        if (!send_sample || !have_layout ||
            static_cast<std::size_t>(sample.eta.cols()) != layout.names.size())
            continue;
        const std::uint64_t at = recording::to_log_time(session);
        {
            std::vector<std::uint64_t> everyone;
            {
                const std::lock_guard lock(mutex_);
                for (const auto& [connection, c] : clients_) everyone.push_back(connection);
            }
            const std::string time = foxglove::time_frame(at);
            for (const std::uint64_t connection : everyone) server_->send_binary(connection, time);
        }
        json.clear();
        recording::encode_sample(json, layout.names, sample, step, hash, status);
        publish(ch_sample_, at, json.text(), true);
        json.clear();
        recording::encode_transforms(json, session, layout, sample);
        publish(ch_tf_, at, json.text(), true);
        json.clear();
        recording::encode_scene_links(json, session, layout, sample);
        publish(ch_scene_, at, json.text(), true);
        if (const std::string fired = recording::trigger_events_line(layout.names, sample.event);
            !fired.empty()) {
            publish(ch_log_, at, log_json(session, recording::kDebug, fired), true);
        }
        const std::lock_guard lock(mutex_);
        ++stats_.samples_sent;
    }
}

}  // namespace shoal
