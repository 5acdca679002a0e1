// A shoal recording opened for reading (replay, verify, snapshot): its mission revisions, and
// its samples found through the MCAP message indexes, so that opening reads only the indexes
// and the chunks that hold mission changes, and finding the sample at any time decompresses
// one chunk, whatever the file's length. A recording cut short (kill -9) opens too, up to its
// last complete chunk; recovery() says what was lost.
#pragma once

#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "record/channels.hpp"
#include "record/mcap_reader.hpp"

namespace shoal {

// Where one sample lies.
struct SampleRef {
    std::uint64_t log_time = 0;  // session time, ns
    std::uint32_t chunk = 0;     // index into the reader's chunks
    std::uint64_t offset = 0;    // of its message record in the decompressed chunk
};

class Recording {
  public:
    // Throws std::runtime_error (unreadable), mcap::FormatError (not MCAP), std::invalid_argument
    // (MCAP, but not a shoal recording, or a message that does not decode).
    explicit Recording(const std::string& path);

    const std::string& path() const { return path_; }
    const mcap::Reader& file() const { return *reader_; }
    const std::optional<mcap::Recovery>& recovery() const { return reader_->recovery(); }

    const std::vector<recording::MissionRevision>& missions() const { return missions_; }
    // The mission revision in force at session time `log_time`.
    const recording::MissionRevision& mission_at(std::uint64_t log_time) const;

    const std::vector<SampleRef>& samples() const { return samples_; }
    std::size_t size() const { return samples_.size(); }
    recording::Sample sample(std::size_t k) const;
    // The last sample at or before session time `log_time` (the first when before it).
    std::size_t sample_index_at(std::uint64_t log_time) const;
    // Decodes samples [from, to) in order, a chunk at a time.
    void samples(std::size_t from, std::size_t to,
                 const std::function<void(std::size_t, const recording::Sample&)>& each) const;

    std::uint64_t start_time() const { return samples_.empty() ? 0 : samples_.front().log_time; }
    std::uint64_t end_time() const { return samples_.empty() ? 0 : samples_.back().log_time; }
    long dropped_samples() const;  // as the recorder wrote in its metadata (0 when unknown)
    // Forgets the decompressed chunks kept for the next read (benchmarks measure cold seeks).
    void drop_cache() const;

  private:
    std::shared_ptr<const std::string> chunk(std::uint32_t index) const;
    std::uint16_t channel_id(std::string_view topic) const;

    std::string path_;
    std::unique_ptr<mcap::Reader> reader_;
    std::vector<recording::MissionRevision> missions_;
    std::vector<SampleRef> samples_;

    mutable std::mutex cache_mutex_;
    mutable std::list<std::pair<std::uint32_t, std::shared_ptr<const std::string>>>
        cache_;  // newest first
};

}  // namespace shoal
