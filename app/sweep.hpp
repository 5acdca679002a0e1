// `shoal sweep SPEC --out DIR [--jobs N] [--shard I/K] [--resume] [--only INDEX] [--mpi]` and
// `shoal sweep merge DIR... --out DIR` (docs/sweeps.md): the command line over study/sweep_*.
#pragma once

#include <memory>
#include <optional>

namespace CLI {
class App;
}

namespace shoal {

class SweepCommandLine {
  public:
    explicit SweepCommandLine(CLI::App& app);
    ~SweepCommandLine();
    // The exit code when `sweep` was given; nothing otherwise.
    std::optional<int> run() const;

  private:
    struct Options;
    std::unique_ptr<Options> options_;
};

}  // namespace shoal
