// `shoal run --out DIR --format h5` (and `shoal export --to h5`): the run's series in one HDF5
// file (Debian's libhdf5), DIR/timeseries.h5. One chunked, compressed dataset per series of
// sim/live/sample_series.hpp, named by its table name and shaped [sample, follower, component]
// ([sample, component] for the leader's), with its units, components, meaning and timeseries.csv
// block as attributes; `t` [sample]; `vehicles` the followers' names; the mission's JSON as the
// file's `mission` attribute. Values are float32 (7 significant digits; t is float64): at 1000
// followers over 800 s the float64 file would be twice the size for digits no plot shows.
// Written by a thread of its own, so the simulation does not wait for the compression: the
// samples are copied into blocks of whole chunks, handed over (at most two in flight; the
// writer hands the written ones back for reuse), each block written as one chunk per series
// (record/h5_chunk_codec.hpp), and the file is written beside its name and renamed into place
// when it is whole. No timestamps: the same run writes the same bytes.
#pragma once

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "sim/report/timeseries.hpp"

namespace shoal {

class ChunkEncoder;

class H5Results final : public SampleWriter {
  public:
    // The file is made by begin() (std::runtime_error when it cannot be), with the model's
    // mission (the one run, --t-end included) as its attribute.
    H5Results(std::string path, SeriesSelection selection);
    ~H5Results() override;
    void begin(const Model& m) override;
    void rebind(const Model& m) override { model_ = &m; }
    void add(const SampleRecord& r) override;
    // Writes what is left, closes the file and renames it into place; throws the writer's
    // error, if it had one.
    void finish() override;

    struct File;  // the HDF5 handles (record/h5_results.cpp)

  private:
    struct Block {
        std::vector<double> t;
        std::vector<std::vector<float>> values;  // per series: samples x followers x width
    };
    void write_loop();
    void write_block(const Block& block, ChunkEncoder& encoder, std::vector<float>& chunk);
    void hand_over();

    std::string path_;
    SeriesSelection selection_;
    const Model* model_ = nullptr;
    int chunk_samples_ = 0;
    std::unique_ptr<File> file_;
    std::unique_ptr<Block> filling_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<std::unique_ptr<Block>> queue_;
    std::vector<std::unique_ptr<Block>> spare_;  // written, for add() to fill again
    bool closing_ = false;
    std::string error_;
    std::thread writer_;
};

}  // namespace shoal
