// Every limit the web server enforces, in one place: the handlers and the transport read them
// from here, docs/security.md lists them (tests/test_api.cpp checks that it quotes each one with
// this value), so a limit and its documentation cannot drift apart.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>

namespace shoal::limits {

// Requests.
inline constexpr std::size_t kMaxBodyBytes = std::size_t{1} << 20;  // larger is 413
inline constexpr std::size_t kMaxHeadBytes = 16 * 1024;  // request line and headers; larger is 431
// Each line of the head, CRLF included: the request line (method, path with its query, version;
// larger is 414) and every header line (larger is 431). cpp-httplib's own limits
// (CPPHTTPLIB_REQUEST_URI_MAX_LENGTH, CPPHTTPLIB_HEADER_MAX_LENGTH) are compiled into Debian's
// library, so they cannot be raised to the head's; the gate refuses beyond them itself, saying so.
inline constexpr std::size_t kMaxLineBytes = 8192;
// Connections: more are accepted by closing the one that has waited longest for its request.
inline constexpr std::size_t kMaxConnections = 512;
// Bytes buffered over all connections still sending their requests; more evicts the oldest.
inline constexpr std::size_t kMaxBufferedBytes = std::size_t{64} << 20;
// From a connection's first byte (or the end of its previous answer) to its whole request head.
inline constexpr auto kHeadTimeout = std::chrono::seconds(10);
// From the end of the head to the whole body.
inline constexpr auto kBodyTimeout = std::chrono::seconds(30);
// A keep-alive connection with no request for this long is closed.
inline constexpr auto kIdleTimeout = std::chrono::seconds(5);
// Writing an answer: a client that reads nothing for this long is dropped.
inline constexpr auto kWriteTimeout = std::chrono::seconds(5);

// The simulation: a command the runner has not taken by then means its thread is stuck; the
// client hears so (503 runner_busy) rather than waiting with it.
inline constexpr auto kCommandTimeout = std::chrono::seconds(10);
// An edit without If-Match that loses a race with another edit is re-applied on the newer
// mission (the client asked for this change, whatever came before), this many times at most.
inline constexpr int kEditAttempts = 5;

// GET /events: state events per second, and the streams open at once (each holds a worker).
inline constexpr double kMinEventRate = 0.1, kMaxEventRate = 100.0, kDefaultEventRate = 10.0;
// Workers kept free for the requests answered at once: event streams and console frame long
// polls, together, hold the others at most (web/worker_holds.hpp); more are refused (503).
inline constexpr int kWorkersKeptFromStreams = 2;

// GET /console/frame long polls.
inline constexpr auto kMaxFrameWait = std::chrono::milliseconds(5000);
inline constexpr auto kDefaultFrameWait = std::chrono::milliseconds(1000);
inline constexpr std::size_t kMaxViewerIdBytes = 64;

// GET /state?wait=...: the longest wait a long poll may ask (and the default), and the slice
// after which it looks again at whether the server is stopping.
inline constexpr auto kMaxStateWait = std::chrono::seconds(60);
inline constexpr auto kDefaultStateWait = std::chrono::seconds(30);
inline constexpr auto kStateWaitSlice = std::chrono::milliseconds(100);

// Vehicle selections (?vehicles=1-50,AUV7): items in one selection.
inline constexpr std::size_t kMaxSelectionItems = 256;

// --allow-host names.
inline constexpr std::size_t kMaxAllowedHosts = 64;

}  // namespace shoal::limits
