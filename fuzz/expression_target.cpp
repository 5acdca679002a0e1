// Expression text as operators type it (delays, disturbances): compiled, then evaluated at a
// few times. std::invalid_argument (does not parse) and std::runtime_error (muparser refuses at
// evaluation) are its refusals; a crash inside muparser shows as a sanitizer report.
#include "fuzz/support.hpp"
#include "fuzz/targets.hpp"
#include "sim/engine/expression.hpp"

namespace shoal::fuzz {

std::string expression_input(std::string_view data) {
    return guarded([&]() -> std::string {
        const std::string text(data.substr(0, data.find('\n')));
        try {
            const TimeExpression e(text);
            for (const double t : {0.0, 0.5, 1.0, -1.0, 100.0, 1e9}) e(t);
        } catch (const std::invalid_argument&) {
        } catch (const std::runtime_error&) {
        }
        return "";
    });
}

}  // namespace shoal::fuzz
