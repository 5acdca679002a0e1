// `shoal compare`: every shipped variant in parallel, the article's Section 4 as tables,
// figures and report.md (study/compare.hpp).
#pragma once

#include <memory>
#include <optional>

namespace CLI {
class App;
}

namespace shoal {

class CompareCommandLine {
  public:
    explicit CompareCommandLine(CLI::App& app);
    ~CompareCommandLine();
    // The exit code when one of its subcommands was given; nothing otherwise.
    std::optional<int> run() const;

  private:
    struct Options;
    std::unique_ptr<Options> options_;
};

}  // namespace shoal
