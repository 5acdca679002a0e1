#include "record/recorder.hpp"

#include <chrono>
#include <stdexcept>

namespace shoal {

namespace {

using Clock = std::chrono::steady_clock;
constexpr const char* kLogName = "shoal";

// What a queued sample holds, roughly: its 5-vectors and trigger flags.
std::size_t sample_bytes(const SampleRecord& r) {
    const auto n = static_cast<std::size_t>(r.eta.cols());
    return sizeof(SampleRecord) + sizeof(double) * 5 * n * recording::kSampleFields.size() + n;
}

std::string fmt(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
}

}  // namespace

Recorder::Recorder(RecorderOptions options) : options_(std::move(options)) {
    writer_ = std::make_unique<mcap::Writer>(options_.path, options_.writer);
    for (const auto& spec : recording::channel_specs(options_.messages)) {
        const std::uint16_t schema =
            writer_->add_schema(spec.schema_name, "jsonschema", spec.schema);
        const std::uint16_t channel =
            writer_->add_channel(schema, std::string(spec.topic), "json",
                                 {{"shoal.format", std::string(recording::kFormatVersion)}});
        if (spec.topic == recording::kMissionTopic) ch_mission_ = channel;
        if (spec.topic == recording::kSampleTopic) ch_sample_ = channel;
        if (spec.topic == recording::kDivergenceTopic) ch_divergence_ = channel;
        if (spec.topic == recording::kLogTopic) ch_log_ = channel;
        if (spec.topic == recording::kTransformsTopic) ch_tf_ = channel;
        if (spec.topic == recording::kSceneTopic) ch_scene_ = channel;
        if (spec.topic == recording::kMessagesTopic) ch_messages_ = channel;
    }
    writer_->flush_chunk();  // the channels are on disk before the first sample
    thread_ = std::thread([this] { writer_loop(); });
}

Recorder::~Recorder() {
    finish();
}

void Recorder::push(Item item, std::size_t bytes, bool droppable) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (stopping_) return;
    if (droppable && queued_bytes_ + bytes > options_.queue_bytes && !queue_.empty()) {
        if (options_.when_full == RecorderOptions::WhenFull::drop) {
            ++stats_.dropped;
            return;
        }
        wake_writer_.notify_one();  // a full queue is the writer's to drain, batch or not
        room_.wait(lock, [&] {
            return stopping_ || queue_.empty() || queued_bytes_ + bytes <= options_.queue_bytes;
        });
        if (stopping_) return;
    }
    queued_bytes_ += bytes;
    queue_.emplace_back(std::move(item), bytes);
    // Waking the writer costs the simulation thread a system call and a context switch: at 1600
    // samples a run that was most of recording's cost to it. Samples wake it a batch at a
    // time (or its flush timeout does); what is never dropped wakes it at once.
    urgent_ = urgent_ || !droppable;
    const bool wake = urgent_ || queue_.size() >= kWakeBatch;
    lock.unlock();
    if (wake) wake_writer_.notify_one();
}

void Recorder::on_mission(MissionChange change, const Mission& mission, std::uint64_t revision,
                          const WorldState& world) {
    // Where the change went in: the world's time and step before it (a reset's new world is at 0).
    const bool starts_over = change == MissionChange::replace || change == MissionChange::reset;
    const double t = starts_over ? last_t_ : world.t;
    const long step = starts_over ? last_step_ : world.step;
    if (starts_over) {
        // The world starts over at t = 0: session time goes on from where it was.
        segment_base_ = session_now_ + mission.sampling.period;
        ended_ = false;
    }
    session_now_ = segment_base_ + world.t;
    last_t_ = world.t;
    last_step_ = world.step;
    layout_due_ = true;
    seen_send_.clear();
    push(MissionItem{change, mission, revision, t, session_now_, step}, sizeof(Mission) + 4096,
         false);
}

void Recorder::track_messages(const Model& model, const WorldState& world) {
    const Messages& box = world.messages;
    const std::size_t links =
        box.leader.links.size() + box.state.links.size() + box.event.links.size();
    const bool fresh = seen_send_.size() != links;
    if (fresh) seen_send_.assign(links, -1.0);
    MessagesItem item{world.t - model.h, session_now_, world.step - 1, {}, {}};
    const double sent_at = static_cast<double>(world.step - 1) * model.h;
    std::size_t index = 0;
    // Messages are held once per sender (sim/engine/messages.hpp): a link's message is its
    // sender's.
    auto scan = [&](int kind, const LinkSet& models, const auto& mailbox) {
        for (std::size_t l = 0; l < models.size(); ++l, ++index) {
            const Reception& rc = mailbox.links[l];
            const int sender = models.sender[l];
            auto entry = [&](const auto& m) {
                return LinkMessage{kind,
                                   models.from[l],
                                   models.to[l],
                                   m.t_send,
                                   m.t_stamp,
                                   arrival_on(model, models, box.records, l, m),
                                   std::vector<double>(m.payload.begin(), m.payload.end())};
            };
            const double current = rc.usable ? mailbox.outbox.at(sender, rc.current).t_send : -1.0;
            if (!fresh && current != seen_send_[index] && current >= 0.0) {
                item.delivered.push_back(entry(mailbox.outbox.at(sender, rc.current)));
            }
            seen_send_[index] = current;
            if (!world.sampled) continue;
            const long newest = mailbox.outbox.next[sender] - 1;
            if (newest <= rc.current || lost_on(model, models, kind + 1, l, newest)) continue;
            const auto& m = mailbox.outbox.at(sender, newest);
            if (m.t_send == sent_at) item.sent.push_back(entry(m));
        }
    };
    scan(0, model.leader_links, box.leader);
    scan(1, model.state_links, box.state);
    scan(2, model.event_links, box.event);
    if (item.sent.empty() && item.delivered.empty()) return;
    const std::size_t bytes = sizeof(MessagesItem) + (item.sent.size() + item.delivered.size()) *
                                                         (sizeof(LinkMessage) + 120);
    push(std::move(item), bytes, true);
}

void Recorder::on_step(const Model& model, const WorldState& world) {
    session_now_ = segment_base_ + world.t;
    last_t_ = world.t;
    last_step_ = world.step;
    if (layout_due_) {
        layout_due_ = false;
        push(LayoutItem{recording::make_layout(model), session_now_}, 4096, false);
    }
    if (options_.messages) track_messages(model, world);
    if (world.sampled) {
        push(SampleItem{world.sample, world.step, state_hash(world), world.status,
                        segment_base_ + world.sample.t},
             sample_bytes(world.sample), true);
    }
    if (world.status != RunStatus::running && !ended_) {
        ended_ = true;
        EndItem end{world.status, world.divergence, "", world.t, session_now_, world.step};
        if (world.status == RunStatus::diverged) end.description = world.divergence.describe(model);
        push(std::move(end), 1024, false);
    }
}

void Recorder::write(Item& item) {
    auto log = [&](double session, int level, const std::string& message) {
        json_.clear();
        recording::encode_log(json_, session, level, kLogName, message);
        writer_->write(ch_log_, recording::to_log_time(session), json_.text());
    };
    std::visit(
        [&](auto& it) {
            using T = std::decay_t<decltype(it)>;
            const std::uint64_t at = recording::to_log_time(it.session);
            if constexpr (std::is_same_v<T, MissionItem>) {
                json_.clear();
                recording::encode_mission(json_, it.change, it.mission, it.revision, it.t, it.step);
                writer_->write(ch_mission_, at, json_.text());
                log(it.session, recording::kInfo,
                    "mission " + std::string(recording::change_name(it.change)) + ": revision " +
                        std::to_string(it.revision) + " at t = " + fmt(it.t) + " s (step " +
                        std::to_string(it.step) + ")");
                ++written_changes_;
            } else if constexpr (std::is_same_v<T, LayoutItem>) {
                layout_ = std::move(it.layout);
                json_.clear();
                recording::encode_scene_entities(json_, it.session, layout_);
                writer_->write(ch_scene_, at, json_.text());
            } else if constexpr (std::is_same_v<T, SampleItem>) {
                json_.clear();
                const SampleRecord& record = it.record;
                recording::encode_sample(json_, layout_.names, record, it.step, it.hash, it.status);
                writer_->write(ch_sample_, at, json_.text());
                json_.clear();
                recording::encode_transforms(json_, it.session, layout_, record);
                writer_->write(ch_tf_, at, json_.text());
                json_.clear();
                recording::encode_scene_links(json_, it.session, layout_, record);
                writer_->write(ch_scene_, at, json_.text());
                const std::string fired =
                    recording::trigger_events_line(layout_.names, record.event);
                if (!fired.empty()) log(it.session, recording::kDebug, fired);
                ++written_samples_;
            } else if constexpr (std::is_same_v<T, EndItem>) {
                if (it.status == RunStatus::diverged) {
                    json_.clear();
                    recording::encode_divergence(json_, it.description, it.divergence, it.step,
                                                 layout_.names);
                    writer_->write(ch_divergence_, at, json_.text());
                    log(it.session, recording::kError, "diverged: " + it.description);
                } else {
                    log(it.session, recording::kInfo, "finished at t = " + fmt(it.t) + " s");
                }
            } else if constexpr (std::is_same_v<T, MessagesItem>) {
                json_.clear();
                auto list = [&](const std::vector<LinkMessage>& v) {
                    json_.begin_array();
                    static constexpr const char* kinds[] = {"leader", "state", "event"};
                    for (const auto& m : v) {
                        auto name = [&](int i) {
                            return i < 0 ? std::string("leader") : layout_.names.at(i);
                        };
                        json_.begin_object()
                            .key("kind")
                            .string(kinds[m.kind])
                            .key("from")
                            .string(name(m.from));
                        json_.key("to")
                            .string(name(m.to))
                            .key("t_send")
                            .number(m.t_send)
                            .key("t_stamp")
                            .number(m.t_stamp);
                        json_.key("arrival_step")
                            .integer(m.arrival_step)
                            .key("payload")
                            .begin_array();
                        for (const double x : m.payload) json_.number(x);
                        json_.end_array().end_object();
                    }
                    json_.end_array();
                };
                json_.begin_object().key("t").number(it.t).key("step").integer(it.step).key("sent");
                list(it.sent);
                json_.key("delivered");
                list(it.delivered);
                json_.end_object();
                writer_->write(ch_messages_, at, json_.text());
            }
        },
        item);
}

void Recorder::writer_loop() {
    auto last_flush = Clock::now();
    const auto idle = std::chrono::duration<double>(options_.flush_seconds);
    for (;;) {
        std::deque<std::pair<Item, std::size_t>> batch;
        long dropped = 0;
        bool stopping = false;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_writer_.wait_for(lock, std::chrono::duration_cast<std::chrono::milliseconds>(idle),
                                  [&] {
                                      return stopping_ || urgent_ || queue_.size() >= kWakeBatch ||
                                             queued_bytes_ >= options_.queue_bytes / 2;
                                  });
            batch.swap(queue_);
            queued_bytes_ = 0;
            urgent_ = false;
            stopping = stopping_;
            dropped = stats_.dropped;
        }
        room_.notify_all();
        if (failed_) {  // a write failed: drain and forget, the simulation goes on
            if (stopping) return;
            continue;
        }
        try {
            for (auto& [item, bytes] : batch) write(item);
            if (dropped > pending_drop_note_) {
                const double session =
                    batch.empty()
                        ? 0.0
                        : std::visit([](const auto& it) { return it.session; }, batch.back().first);
                json_.clear();
                recording::encode_log(json_, session, recording::kWarning, kLogName,
                                      "the recorder dropped " +
                                          std::to_string(dropped - pending_drop_note_) +
                                          " samples: its queue was full");
                writer_->write(ch_log_, recording::to_log_time(session), json_.text());
                pending_drop_note_ = dropped;
            }
            if (batch.empty() || Clock::now() - last_flush >= idle) {
                if (writer_->chunk_bytes() > 0) writer_->flush_chunk();
                last_flush = Clock::now();
            }
            if (stopping) {
                writer_->add_metadata("shoal.recording",
                                      {{"format", std::string(recording::kFormatVersion)},
                                       {"samples", std::to_string(written_samples_)},
                                       {"dropped_samples", std::to_string(dropped)},
                                       {"mission_changes", std::to_string(written_changes_)}});
                writer_->close();
            }
            {
                const std::lock_guard<std::mutex> lock(mutex_);
                stats_.samples = written_samples_;
                stats_.mission_changes = written_changes_;
                stats_.messages = writer_->messages();
                stats_.bytes = writer_->file_bytes();
            }
            if (stopping) return;
        } catch (const std::exception& e) {
            failed_ = true;
            const std::lock_guard<std::mutex> lock(mutex_);
            stats_.error = e.what();
            if (stopping) return;
        }
    }
}

RecorderStats Recorder::finish() {
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (finished_) return stats_;
        finished_ = true;
        stopping_ = true;
    }
    wake_writer_.notify_all();
    room_.notify_all();
    thread_.join();
    writer_.reset();
    return stats();
}

RecorderStats Recorder::stats() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
}

}  // namespace shoal
