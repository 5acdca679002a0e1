// `shoal serve MISSION [--port P] [--listen H] [--token T] ...`: the options of the live mission
// behind the HTTP API and its console (app/serve.hpp).
#pragma once

#include <memory>
#include <optional>

namespace CLI {
class App;
}

namespace shoal {

class ServeCommandLine {
  public:
    explicit ServeCommandLine(CLI::App& app);
    ~ServeCommandLine();
    // The exit code when `serve` was given; nothing otherwise.
    std::optional<int> run() const;

  private:
    struct Options;
    std::unique_ptr<Options> options_;
};

}  // namespace shoal
