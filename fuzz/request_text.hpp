// The API fuzz target's input: requests written as HTTP/1.1 writes them, without the version,
// and separated by a line "----":
//
//     PATCH /api/v1/gains?x=1
//     Content-Type: application/json
//     Authorization: Bearer fuzz-token
//
//     {"controller": {"kappa2": 3}}
//     ----
//     GET /api/v1/state
//
// The target is split at '?' into the percent-decoded path and the query (key=value pairs joined
// by '&', '+' a space), as cpp-httplib hands them to web/server.cpp.
#pragma once

#include <string_view>
#include <vector>

#include "web/api.hpp"

namespace shoal::fuzz {

inline constexpr std::size_t kMaxRequestsPerInput = 8;

std::vector<ApiRequest> parse_request_text(std::string_view data);

}  // namespace shoal::fuzz
