// The web console's routes (docs/api.md, "Web console") and its page: frames as JPEG by long
// poll, input batches, widget rectangles, status. The console itself is behind ConsoleService.
#include "web/console_page.hpp"
#include "web/handlers.hpp"
#include "web/limits.hpp"

namespace shoal {

namespace {

// A server made without a console service (an API-only embedding, the tests').
constexpr const char* kNoConsole = "this server has no web console";

ConsoleService& available(ConsoleService* console) {
    if (console == nullptr) throw ApiError(503, "console_unavailable", kNoConsole);
    if (const std::string why = console->unavailable_reason(); !why.empty()) {
        throw ApiError(503, "console_unavailable", why);
    }
    return *console;
}

}  // namespace

// The web console's page (assets/console/index.html, compiled in): it shows the console's frames,
// forwards input, and links the API reference; without a console it says why.
ApiResponse get_page(const ApiContext&, const ApiRequest&, const Params&) {
    ApiResponse r;
    r.content_type = "text/html; charset=utf-8";
    r.headers["Cache-Control"] = "no-cache";
    r.body = std::string(console_page());
    return r;
}

ApiResponse get_console(const ApiContext& ctx, const ApiRequest&, const Params&) {
    if (ctx.console == nullptr) {
        return json_response({{"available", false}, {"reason", kNoConsole}});
    }
    return json_response(ctx.console->status());
}

ApiResponse get_console_frame(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    ConsoleService& c = available(ctx.console);
    std::uint64_t after = 0;
    if (const std::string* s = find_query(req, "after")) {
        const auto value = parse_number<std::uint64_t>(trim(*s));
        if (!value) {
            throw ApiError(400, "bad_query", "after must be a frame seq (a whole number)", "after");
        }
        after = *value;
    }
    auto wait = limits::kDefaultFrameWait;
    if (const std::string* s = find_query(req, "wait_ms")) {
        const auto value = parse_number<long>(trim(*s));
        if (!value || *value < 0 || *value > limits::kMaxFrameWait.count()) {
            throw ApiError(400, "bad_query",
                           "wait_ms must be a whole number of ms in [0, " +
                               std::to_string(limits::kMaxFrameWait.count()) + "]",
                           "wait_ms");
        }
        wait = std::chrono::milliseconds(*value);
    }
    const std::string* viewer = find_query(req, "viewer");
    if (viewer != nullptr && (viewer->empty() || viewer->size() > limits::kMaxViewerIdBytes)) {
        throw ApiError(400, "bad_query",
                       "viewer must be an id of 1 to " + std::to_string(limits::kMaxViewerIdBytes) +
                           " characters",
                       "viewer");
    }
    // Waiting holds this worker, so a wait takes a hold from the budget the event streams share
    // (web/worker_holds.hpp). Beyond it the poll does not wait: a newer frame is still sent at
    // once, and without one the client hears that the slots are taken (503 with Retry-After),
    // not a 204 that a page would ask again at once.
    WorkerHolds::Hold hold;
    const bool refused =
        wait.count() > 0 && ctx.holds != nullptr && !(hold = ctx.holds->try_take());
    if (refused) wait = std::chrono::milliseconds(0);
    const auto frame = c.wait_frame(after, wait, viewer != nullptr ? *viewer : "anonymous");
    available(ctx.console);  // it may have failed while we waited
    if (!frame && refused) {
        ApiError e(503, "too_many_long_polls",
                   ctx.holds->full() + "; retry in a moment, or ask with wait_ms=0");
        e.headers["Retry-After"] = "1";
        throw e;
    }
    ApiResponse r;
    r.headers["Cache-Control"] = "no-store";
    if (!frame) {
        r.status = 204;
        r.content_type.clear();
        return r;
    }
    r.content_type = "image/jpeg";
    r.body = *frame->jpeg;
    r.headers["X-Frame-Seq"] = std::to_string(frame->seq);
    r.headers["X-Input-Seq"] = std::to_string(frame->input_seq);
    r.headers["X-Frame-Time"] = nlohmann::json(frame->t).dump();
    r.headers["X-Frame-Width"] = std::to_string(frame->width);
    r.headers["X-Frame-Height"] = std::to_string(frame->height);
    return r;
}

ApiResponse post_console_input(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    ConsoleService& c = available(ctx.console);
    const nlohmann::json body = parse_body(req);
    try {
        return json_response({{"input_seq", c.push_input(body)}});
    } catch (const ConsoleInputError& e) {
        throw ApiError(422, "invalid_input", e.what(), e.path);
    }
}

ApiResponse get_console_widgets(const ApiContext& ctx, const ApiRequest&, const Params&) {
    return json_response(available(ctx.console).widgets());
}

}  // namespace shoal
