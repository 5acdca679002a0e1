#include "web/selection.hpp"

#include <algorithm>
#include <unordered_map>

#include "web/limits.hpp"

namespace shoal {

namespace {

[[noreturn]] void refuse(const char* param, const std::string& message) {
    throw ApiError(400, "bad_query", message, param);
}

}  // namespace

std::vector<int> parse_vehicles(std::string_view text, const std::vector<std::string>& names,
                                const char* param) {
    const int n = static_cast<int>(names.size());
    std::vector<int> out;
    std::vector<char> taken(names.size(), 0);
    const auto take = [&](int i) {
        if (!taken[static_cast<std::size_t>(i)]) {
            taken[static_cast<std::size_t>(i)] = 1;
            out.push_back(i);
        }
    };
    std::unordered_map<std::string_view, int> by_name;  // built at the first name
    const auto parts = split(text, ',');
    if (parts.size() > limits::kMaxSelectionItems) {
        refuse(param, "at most " + std::to_string(limits::kMaxSelectionItems) +
                          " items (names or ranges such as 1-50), got " +
                          std::to_string(parts.size()));
    }
    for (const std::string_view raw : parts) {
        const std::string_view item = trim(raw);
        if (item.empty()) refuse(param, "an empty item; give names or ranges such as 1-50,AUV7");
        // Digits and a dash are an index or a range; anything else a name (looked up in a map
        // made once, at the first name: a fleet of 10 000 is not scanned per item).
        const bool numeric = item.find_first_not_of("0123456789-") == std::string_view::npos;
        if (!numeric && by_name.empty()) {
            for (int i = 0; i < n; ++i) by_name.emplace(names[static_cast<std::size_t>(i)], i);
        }
        if (const auto it = by_name.find(item); !numeric && it != by_name.end()) {
            take(it->second);
            continue;
        }
        if (item == "all") {
            for (int i = 0; i < n; ++i) take(i);
            continue;
        }
        if (item == "none") continue;
        const std::size_t dash = item.find('-');
        const auto first = parse_number<int>(item.substr(0, dash));
        const auto last =
            dash == std::string_view::npos ? first : parse_number<int>(item.substr(dash + 1));
        if (!first || !last) {
            refuse(param, "'" + std::string(item) +
                              "' is neither a follower's name nor a range such as 1-50");
        }
        if (*first < 1 || *last > n || *first > *last) {
            refuse(param, "'" + std::string(item) + "' is not within the followers 1.." +
                              std::to_string(n) + (*first > *last ? " (a range goes up)" : ""));
        }
        for (int i = *first; i <= *last; ++i) take(i - 1);
    }
    return out;
}

std::optional<std::vector<int>> vehicles_query(const ApiRequest& req,
                                               const std::vector<std::string>& names) {
    const std::string* v = find_query(req, "vehicles");
    if (v == nullptr) return std::nullopt;
    return parse_vehicles(*v, names);
}

StateFields all_state_fields() {
    StateFields f;
    for (const SampleSeries& s : sample_series()) {
        if (s.state != nullptr) f.series.push_back(&s);
    }
    return f;
}

StateFields fields_query(const ApiRequest& req) {
    const std::string* text = find_query(req, "fields");
    if (text == nullptr) return all_state_fields();
    const StateFields all = all_state_fields();
    StateFields out;
    out.events = false;
    for (const std::string_view raw : split(*text, ',')) {
        const std::string_view name = trim(raw);
        if (name == "events") {
            out.events = true;
            continue;
        }
        const auto it = std::find_if(all.series.begin(), all.series.end(),
                                     [&](const SampleSeries* s) { return name == s->state; });
        if (it == all.series.end()) {
            std::vector<std::string> known;
            for (const SampleSeries* s : all.series) known.emplace_back(s->state);
            known.emplace_back("events");
            refuse("fields",
                   "unknown field '" + std::string(name) + "'; known: " + join(known, ", "));
        }
        if (std::find(out.series.begin(), out.series.end(), *it) == out.series.end()) {
            out.series.push_back(*it);
        }
    }
    // Table order, whatever the order asked.
    std::sort(out.series.begin(), out.series.end());
    return out;
}

}  // namespace shoal
