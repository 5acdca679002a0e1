// What `shoal run --out DIR` and `shoal export` write beside metrics.json: timeseries.csv (wide,
// or --tidy) or timeseries.h5 (--format h5), of the --series and --vehicles chosen (the API's
// names and selection syntax, docs/api.md). Options and files, for both commands.
#pragma once

#include <fstream>
#include <memory>
#include <string>

#include "sim/mission/mission.hpp"
#include "sim/report/timeseries.hpp"

namespace CLI {
class App;
}

namespace shoal {

struct ResultsOptions {
    std::string dir, format = "csv", series, vehicles;
    bool tidy = false;
};

// --format, --tidy, --series, --vehicles on `command` (--out is the command's own).
void add_results_options(CLI::App& command, ResultsOptions& o);

// The series file of `o` in o.dir for a run of `mission`, made (the folder too) and checked by
// the file rules; std::runtime_error naming the option or the file otherwise.
class ResultsFile {
  public:
    ResultsFile(const ResultsOptions& o, const Mission& mission);
    SampleWriter& writer() { return *writer_; }
    const std::string& path() const { return path_; }
    // After the writer's finish(): throws when the CSV stream failed on the way.
    void check() const;

  private:
    std::string path_;
    std::ofstream csv_;
    std::unique_ptr<SampleWriter> writer_;
};

}  // namespace shoal
