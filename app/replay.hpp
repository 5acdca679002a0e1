// `shoal replay FILE`: what a recording holds (and, for one cut short, what was lost);
// every chunk is read back and checked; `--verify` re-simulates it and compares every recorded
// sample, its state hash and every recorded value bit for bit (record/verify.hpp); `--headless` or
// `--console MODE` plays it in the console behind the read-only HTTP API (record/playback.hpp,
// app/present.hpp). Registered on the command line by ReplayCommandLine, like app/console.hpp.
#pragma once

#include <memory>
#include <optional>

namespace CLI {
class App;
}

namespace shoal {

class ReplayCommandLine {
  public:
    explicit ReplayCommandLine(CLI::App& app);
    ~ReplayCommandLine();
    // The exit code when `replay` was given; nothing otherwise.
    std::optional<int> run() const;

  private:
    struct Options;
    std::unique_ptr<Options> options_;
};

}  // namespace shoal
