// `shoal snapshot` (the console drawn off-screen to a PNG at a simulated time, or timed) and
// `shoal console` (the console in a GLFW window): registered on the command line by
// ConsoleCommandLine, run when one of them was parsed.
#pragma once

#include <memory>
#include <optional>

namespace CLI {
class App;
}

namespace shoal {

class ConsoleCommandLine {
  public:
    explicit ConsoleCommandLine(CLI::App& app);
    ~ConsoleCommandLine();
    // The exit code when `snapshot` or `console` was given; nothing otherwise. Lets MissionError
    // through (main turns it into exit code 2).
    std::optional<int> run() const;

  private:
    struct Options;
    std::unique_ptr<Options> options_;
};

}  // namespace shoal
