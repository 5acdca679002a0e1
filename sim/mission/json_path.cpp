// Mission paths to JSON pointers (sim/mission/json_path.hpp).
#include "sim/mission/json_path.hpp"

#include <stdexcept>

namespace shoal {

using nlohmann::json;

json::json_pointer json_path_pointer(const std::string& path) {
    if (path.empty()) throw std::invalid_argument("empty mission path");
    std::string pointer;
    std::size_t k = 0;
    while (k < path.size()) {
        if (path[k] == '.') {
            ++k;
            continue;
        }
        if (path[k] == '[') {
            const std::size_t end = path.find(']', k);
            const std::string index =
                end == std::string::npos ? "" : path.substr(k + 1, end - k - 1);
            if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos) {
                throw std::invalid_argument("malformed mission path '" + path +
                                            "': [index] must be a whole number");
            }
            pointer += "/" + index;
            k = end + 1;
            continue;
        }
        const std::size_t end = path.find_first_of(".[", k);
        std::string key = path.substr(k, end == std::string::npos ? std::string::npos : end - k);
        for (std::size_t t; (t = key.find('~')) != std::string::npos;) key.replace(t, 1, "~0");
        for (std::size_t t; (t = key.find('/')) != std::string::npos;) key.replace(t, 1, "~1");
        pointer += "/" + key;
        k = end == std::string::npos ? path.size() : end;
    }
    return json::json_pointer(pointer);
}

}  // namespace shoal
