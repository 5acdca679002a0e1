// HTTP messages as plain data, and the small pieces every handler uses to read a request
// (headers, query parameters, the JSON body, If-Match) and to write a response (JSON, the
// revision tags, the one error body). No sockets here: web/server.* carries the bytes.
#pragma once

#include <charconv>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace shoal {

// Header names are matched case-insensitively (HTTP semantics), whatever their spelling here.
struct ApiRequest {
    std::string method, path;  // path without the query string, percent-decoded
    std::map<std::string, std::string> query, headers;
    std::string body;
};

class EventStream;

struct ApiResponse {
    int status = 200;
    std::string content_type = "application/json";
    std::string body;
    std::map<std::string, std::string> headers;
    // Set for GET /events only: the body is this stream, which the transport pumps until the
    // client leaves or the server stops.
    std::shared_ptr<EventStream> stream;
};

// The error body every failure carries: {"error": {"code", "type", "message", "path"}}; `code`
// is the HTTP status (as llama.cpp's server does), `type` names the failure for scripts, `path`
// is the JSON path of the offending field or parameter (null when there is none).
ApiResponse error_response(int status, const std::string& type, const std::string& message,
                           const std::string& path = "");

// A refusal with its status, thrown by handlers; the API's one error wrapper turns it into
// error_response (with `headers` added, such as Allow or WWW-Authenticate).
struct ApiError : std::runtime_error {
    ApiError(int status_, std::string type_, const std::string& message, std::string path_ = "")
        : std::runtime_error(message),
          status(status_),
          type(std::move(type_)),
          path(std::move(path_)) {}
    int status;
    std::string type;
    std::string path;
    std::map<std::string, std::string> headers;
};

// ---- text ---------------------------------------------------------------------------------

bool iequals(std::string_view a, std::string_view b);
// ASCII lower case (header names, host names).
std::string lower(std::string_view s);
std::string_view trim(std::string_view s);  // spaces and tabs
std::vector<std::string_view> split(std::string_view s, char sep);
std::string join(const std::vector<std::string>& parts, const char* sep);

// The whole of `s` as a T, or nullopt (no sign, space or trailing text tolerated beyond what
// std::from_chars reads).
template <class T>
std::optional<T> parse_number(std::string_view s) {
    T value{};
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
    return value;
}

// Compares every byte whatever the mismatch, so response timing does not reveal how much of a
// secret a guess got right.
bool same_secret(std::string_view given, std::string_view secret);

// ---- reading a request --------------------------------------------------------------------

const std::string* find_header(const ApiRequest& r, std::string_view name);
const std::string* find_query(const ApiRequest& r, const std::string& name);
// The media type of Content-Type, lower case, parameters (charset) dropped; empty when absent.
std::string media_type(const ApiRequest& r);
// The JSON body; 400 malformed_json when absent or unreadable.
nlohmann::json parse_body(const ApiRequest& r);
// If-Match carries the mission revision the client saw: 7, "7" (an ETag) or W/"7"; * and no
// header are no condition. 400 bad_header otherwise.
std::optional<std::uint64_t> if_match(const ApiRequest& r);
// 422 invalid_body unless `body` is an object ("must be " + what).
void require_object(const nlohmann::json& body, const std::string& path, const char* what);
// 422 invalid_body naming the first key not in `allowed`, as strictly as the mission loader.
void only_keys(const nlohmann::json& body, std::initializer_list<std::string_view> allowed);

// ---- writing a response -------------------------------------------------------------------

std::string dump(const nlohmann::json& j);  // compact; invalid UTF-8 replaced, never thrown
ApiResponse json_response(const nlohmann::json& body, int status = 200);
// X-Revision and the ETag "N" of a response about mission revision N.
void tag_revision(ApiResponse& r, std::uint64_t revision);

}  // namespace shoal
