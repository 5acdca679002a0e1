#include "record/recording.hpp"

#include <algorithm>
#include <stdexcept>

namespace shoal {

namespace {

constexpr std::size_t kCachedChunks = 4;

// A message index record's entries: (log time, offset in the decompressed chunk).
std::vector<std::pair<std::uint64_t, std::uint64_t>> index_entries(std::string_view file,
                                                                   std::uint64_t at) {
    // The offset comes from the file's chunk index: damage may point it anywhere.
    if (at > file.size()) {
        throw mcap::FormatError("message index at byte " + std::to_string(at) +
                                " lies past the end of the file (" + std::to_string(file.size()) +
                                " bytes)");
    }
    mcap::ByteReader head(file.substr(at, 9), "message index", at);
    if (static_cast<mcap::Op>(head.u8()) != mcap::Op::message_index)
        head.fail("not a message index record");
    const std::uint64_t length = head.u64();
    if (length > file.size() - at - 9) head.fail("runs past the end of the file");
    mcap::ByteReader r(file.substr(at + 9, length), "message index", at + 9);
    r.u16();
    mcap::ByteReader entries(r.raw(r.u32()), "message index entries", at + 15);
    std::vector<std::pair<std::uint64_t, std::uint64_t>> out;
    while (!entries.done()) {
        const std::uint64_t t = entries.u64();
        out.emplace_back(t, entries.u64());
    }
    std::sort(out.begin(), out.end());
    return out;
}

mcap::MessageView message_at(const std::string& records, std::uint64_t offset) {
    // The offset comes from the file's message index: damage may point it anywhere.
    if (offset > records.size()) {
        throw mcap::FormatError("the message index points to byte " + std::to_string(offset) +
                                " of a chunk of " + std::to_string(records.size()) + " bytes");
    }
    mcap::ByteReader r(std::string_view(records).substr(offset), "message", offset);
    if (static_cast<mcap::Op>(r.u8()) != mcap::Op::message)
        r.fail("the message index points to no message");
    const std::uint64_t length = r.u64();
    return mcap::parse_message(r.raw(length), offset + 9);
}

// What a recovered file's scan stopped at, when that was damage: the likelier reason a file
// opens without its channels or its first mission.
std::string damage_note(const mcap::Reader& reader) {
    const auto& r = reader.recovery();
    return r && !r->damage.empty() ? " (its data section was read up to damage: " + r->damage + ")"
                                   : "";
}

}  // namespace

Recording::Recording(const std::string& path)
    : path_(path), reader_(std::make_unique<mcap::Reader>(path)) {
    const mcap::Channel* mission = reader_->channel(recording::kMissionTopic);
    const mcap::Channel* sample = reader_->channel(recording::kSampleTopic);
    if (mission == nullptr || sample == nullptr) {
        throw std::invalid_argument(path + " is an MCAP file but not a shoal recording (no " +
                                    std::string(recording::kMissionTopic) + " or " +
                                    std::string(recording::kSampleTopic) + " channel)" +
                                    damage_note(*reader_));
    }
    // The samples from the message indexes alone; the missions from the few chunks that hold them.
    const auto& chunks = reader_->chunks();
    for (std::uint32_t c = 0; c < chunks.size(); ++c) {
        const auto& info = chunks[c];
        if (const auto it = info.index_offsets.find(sample->id); it != info.index_offsets.end()) {
            for (const auto& [t, offset] : index_entries(reader_->bytes(), it->second)) {
                samples_.push_back({t, c, offset});
            }
        }
        if (info.index_offsets.count(mission->id)) {
            const auto records = chunk(c);
            for (const auto& [t, offset] :
                 index_entries(reader_->bytes(), info.index_offsets.at(mission->id))) {
                const mcap::MessageView m = message_at(*records, offset);
                try {
                    recording::MissionRevision rev = recording::decode_mission(m.data);
                    rev.log_time = m.log_time;
                    missions_.push_back(std::move(rev));
                } catch (const std::exception& e) {
                    throw std::invalid_argument(path + ": mission message at " +
                                                std::to_string(m.log_time) +
                                                " ns does not decode: " + e.what());
                }
            }
        }
    }
    std::stable_sort(samples_.begin(), samples_.end(), [](const SampleRef& a, const SampleRef& b) {
        return a.log_time < b.log_time;
    });
    if (missions_.empty() || missions_.front().change != MissionChange::start) {
        throw std::invalid_argument(path + ": the recording does not start with its mission" +
                                    damage_note(*reader_));
    }
}

std::uint16_t Recording::channel_id(std::string_view topic) const {
    return reader_->channel(topic)->id;
}

std::shared_ptr<const std::string> Recording::chunk(std::uint32_t index) const {
    {
        const std::lock_guard<std::mutex> lock(cache_mutex_);
        for (auto it = cache_.begin(); it != cache_.end(); ++it) {
            if (it->first == index) {
                cache_.splice(cache_.begin(), cache_, it);
                return it->second;
            }
        }
    }
    auto records =
        std::make_shared<const std::string>(reader_->chunk_records(reader_->chunks().at(index)));
    const std::lock_guard<std::mutex> lock(cache_mutex_);
    cache_.emplace_front(index, records);
    if (cache_.size() > kCachedChunks) cache_.pop_back();
    return records;
}

const recording::MissionRevision& Recording::mission_at(std::uint64_t log_time) const {
    const auto it = std::upper_bound(
        missions_.begin(), missions_.end(), log_time,
        [](std::uint64_t t, const recording::MissionRevision& m) { return t < m.log_time; });
    return it == missions_.begin() ? missions_.front() : *std::prev(it);
}

recording::Sample Recording::sample(std::size_t k) const {
    const SampleRef& ref = samples_.at(k);
    const auto records = chunk(ref.chunk);
    const mcap::MessageView m = message_at(*records, ref.offset);
    try {
        recording::Sample s = recording::decode_sample(m.data);
        s.log_time = m.log_time;
        return s;
    } catch (const std::exception& e) {
        throw std::invalid_argument(path_ + ": sample " + std::to_string(k) +
                                    " does not decode: " + e.what());
    }
}

std::size_t Recording::sample_index_at(std::uint64_t log_time) const {
    const auto it =
        std::upper_bound(samples_.begin(), samples_.end(), log_time,
                         [](std::uint64_t t, const SampleRef& s) { return t < s.log_time; });
    return it == samples_.begin() ? 0 : static_cast<std::size_t>(it - samples_.begin()) - 1;
}

void Recording::samples(
    std::size_t from, std::size_t to,
    const std::function<void(std::size_t, const recording::Sample&)>& each) const {
    for (std::size_t k = from; k < std::min(to, samples_.size()); ++k) each(k, sample(k));
}

void Recording::drop_cache() const {
    const std::lock_guard<std::mutex> lock(cache_mutex_);
    cache_.clear();
}

long Recording::dropped_samples() const {
    const auto it = reader_->metadata().find("shoal.recording");
    if (it == reader_->metadata().end()) return 0;
    const auto d = it->second.find("dropped_samples");
    return d == it->second.end() ? 0 : std::stol(d->second);
}

}  // namespace shoal
