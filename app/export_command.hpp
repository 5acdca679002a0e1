// `shoal export RECORDING.mcap --to h5|csv --out DIR`: a recording's samples as the results
// files of `shoal run --out` (app/results_options.hpp), for tools that read HDF5 or CSV.
#pragma once

#include <memory>
#include <optional>

namespace CLI {
class App;
}

namespace shoal {

class ExportCommandLine {
  public:
    explicit ExportCommandLine(CLI::App& app);
    ~ExportCommandLine();
    std::optional<int> run() const;

  private:
    struct Options;
    std::unique_ptr<Options> options_;
};

}  // namespace shoal
