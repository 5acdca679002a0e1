#include "web/http_message.hpp"

#include <algorithm>
#include <cctype>

namespace shoal {

using nlohmann::json;

ApiResponse error_response(int status, const std::string& type, const std::string& message,
                           const std::string& path) {
    return json_response({{"error",
                           {{"code", status},
                            {"type", type},
                            {"message", message},
                            {"path", path.empty() ? json(nullptr) : json(path)}}}},
                         status);
}

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

bool iequals(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) ==
                      std::tolower(static_cast<unsigned char>(y));
           });
}

std::string_view trim(std::string_view s) {
    const auto space = [](char c) { return c == ' ' || c == '\t'; };
    while (!s.empty() && space(s.front())) s.remove_prefix(1);
    while (!s.empty() && space(s.back())) s.remove_suffix(1);
    return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
    std::vector<std::string_view> out;
    for (std::size_t start = 0;;) {
        const std::size_t end = s.find(sep, start);
        out.push_back(
            s.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
        if (end == std::string_view::npos) return out;
        start = end + 1;
    }
}

std::string join(const std::vector<std::string>& parts, const char* sep) {
    std::string out;
    for (std::size_t k = 0; k < parts.size(); ++k) {
        if (k > 0) out += sep;
        out += parts[k];
    }
    return out;
}

bool same_secret(std::string_view given, std::string_view secret) {
    if (secret.empty()) return false;
    std::size_t diff = given.size() ^ secret.size();
    for (std::size_t i = 0; i < given.size(); ++i) {
        diff |= static_cast<unsigned char>(given[i]) ^
                static_cast<unsigned char>(secret[i % secret.size()]);
    }
    return diff == 0;
}

const std::string* find_header(const ApiRequest& r, std::string_view name) {
    for (const auto& [key, value] : r.headers) {
        if (iequals(key, name)) return &value;
    }
    return nullptr;
}

const std::string* find_query(const ApiRequest& r, const std::string& name) {
    const auto it = r.query.find(name);
    return it == r.query.end() ? nullptr : &it->second;
}

std::string media_type(const ApiRequest& r) {
    const std::string* h = find_header(r, "Content-Type");
    if (h == nullptr) return "";
    std::string type(trim(split(*h, ';').front()));
    for (char& c : type) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return type;
}

json parse_body(const ApiRequest& r) {
    if (r.body.empty()) throw ApiError(400, "malformed_json", "this request needs a JSON body");
    try {
        return json::parse(r.body);
    } catch (const json::parse_error& e) {
        throw ApiError(400, "malformed_json", std::string("malformed JSON: ") + e.what());
    } catch (const json::out_of_range& e) {
        // The parser's other refusal: a number beyond a double's range, such as 1e400 (found by
        // the api fuzz target: it answered 500).
        throw ApiError(400, "malformed_json",
                       std::string("a number in the JSON body is out of range: ") + e.what());
    }
}

std::optional<std::uint64_t> if_match(const ApiRequest& r) {
    const std::string* h = find_header(r, "If-Match");
    if (h == nullptr) return std::nullopt;
    std::string_view v = trim(*h);
    if (v == "*") return std::nullopt;
    if (v.starts_with("W/")) v.remove_prefix(2);
    if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
    const auto revision = parse_number<std::uint64_t>(v);
    if (!revision) {
        throw ApiError(400, "bad_header",
                       "If-Match must carry a mission revision number, got '" + *h + "'",
                       "If-Match");
    }
    return revision;
}

void require_object(const json& body, const std::string& path, const char* what) {
    if (!body.is_object()) {
        throw ApiError(422, "invalid_body", std::string("must be ") + what, path);
    }
}

void only_keys(const json& body, std::initializer_list<std::string_view> allowed) {
    for (const auto& item : body.items()) {
        if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
            throw ApiError(422, "invalid_body", "unknown key", item.key());
        }
    }
}

std::string dump(const json& j) {
    return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

ApiResponse json_response(const json& body, int status) {
    ApiResponse r;
    r.status = status;
    r.body = dump(body);
    return r;
}

void tag_revision(ApiResponse& r, std::uint64_t revision) {
    r.headers["X-Revision"] = std::to_string(revision);
    // Appended piece by piece: GCC 12 misreports `"\"" + std::string` (-Wrestrict, PR 105329).
    std::string tag = "\"";
    tag += std::to_string(revision);
    tag += '"';
    r.headers["ETag"] = std::move(tag);
}

}  // namespace shoal
