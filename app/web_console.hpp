// The web console as the HTTP API sees it (web/console_service.hpp), made of ui's RemoteConsole:
// the one place where web/ and ui/ meet, so neither depends on the other.
#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "sim/live/runner.hpp"
#include "ui/remote_console.hpp"
#include "web/console_service.hpp"

namespace shoal {

class WebConsole final : public ConsoleService {
  public:
    // No console yet: every request is told `reason` (503) until start().
    explicit WebConsole(std::string reason);
    ~WebConsole() override;

    void start(RunSource& runner, RemoteConsoleOptions options);
    void stop();  // joins the render thread; requests get `reason` again

    std::string unavailable_reason() const override;
    std::shared_ptr<const ConsoleFrame> wait_frame(std::uint64_t after,
                                                   std::chrono::milliseconds timeout,
                                                   const std::string& viewer) override;
    std::uint64_t push_input(const nlohmann::json& batch) override;
    nlohmann::json widgets() const override;
    nlohmann::json status() const override;

    // How long GET /console/widgets may wait for a frame to be drawn for it.
    static constexpr std::chrono::milliseconds kWidgetsWait{3000};

  private:
    std::shared_ptr<RemoteConsole> console() const;

    mutable std::mutex mutex_;
    std::string reason_;
    std::shared_ptr<RemoteConsole> console_;
};

}  // namespace shoal
