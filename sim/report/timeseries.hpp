// The per-sample time series a run writes (`shoal run --out`): which series and followers
// (`--series`, `--vehicles`), and timeseries.csv in its wide layout (one row per sample: t, the
// leader's blocks, then per follower its blocks; the layout of sim/live/sample_series.hpp's
// table) or its long (tidy) one (t, vehicle, quantity, component, value: one row per value).
// The HDF5 file of record/h5_results.hpp is fed the same way.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "sim/engine/world.hpp"
#include "sim/live/sample_series.hpp"

namespace shoal {

// What a results file holds: series of the table, in table order, and followers (0-based).
struct SeriesSelection {
    std::vector<const SampleSeries*> series;
    std::vector<int> followers;
};

// The series timeseries.csv has always held (those with a `csv` block name), every follower.
SeriesSelection default_selection(int followers);
// `--series NAME,...`: history names of the table (eta, d, events, formation_error, leader, ...),
// kept in table order. Throws std::invalid_argument naming an unknown one and the known ones.
std::vector<const SampleSeries*> parse_series(std::string_view list);
// A series' name in files: its timeseries.csv block name, else its table name.
const char* file_name(const SampleSeries& s);

// Receives a run's samples (run_mission's RunOptions::samples): begin once with the model, add
// at every sample, finish at the end (or when the run stops early).
class SampleWriter {
  public:
    virtual ~SampleWriter() = default;
    virtual void begin(const Model& m) = 0;
    // A timeline action or live edit rebuilt the model (same followers): read this one from now.
    virtual void rebind(const Model& m) = 0;
    virtual void add(const SampleRecord& r) = 0;
    virtual void finish() = 0;
};

enum class CsvLayout { wide, tidy };

// timeseries.csv. Numbers as printf's %.9g (t as %.6g), non-finite as nan / inf.
class TimeseriesCsv final : public SampleWriter {
  public:
    TimeseriesCsv(std::ostream& out, CsvLayout layout, SeriesSelection selection);
    void begin(const Model& m) override;
    void rebind(const Model& m) override { model_ = &m; }
    void add(const SampleRecord& r) override;
    void finish() override;

  private:
    std::ostream& out_;
    CsvLayout layout_;
    SeriesSelection selection_;
    const Model* model_ = nullptr;
    std::vector<std::string> names_;  // the selected followers' names
    std::string row_;                 // reused: one write per sample
};

}  // namespace shoal
