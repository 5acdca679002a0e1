// `shoal run`, `bounds`, `validate` and `mission-docs`: one mission, headless (its report,
// its theorem bounds, its check), and the mission field table.
#pragma once

#include <memory>
#include <optional>

namespace CLI {
class App;
}

namespace shoal {

class RunCommandLine {
  public:
    explicit RunCommandLine(CLI::App& app);
    ~RunCommandLine();
    // The exit code when one of its subcommands was given; nothing otherwise.
    std::optional<int> run() const;

  private:
    struct Options;
    std::unique_ptr<Options> options_;
};

}  // namespace shoal
