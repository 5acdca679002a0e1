// Text helpers and per-run figures shared by the sections of the compare report.
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "study/compare_report.hpp"

namespace shoal::compare {

std::string num(double x, int precision) {
    if (std::isnan(x)) return "-";
    if (std::isinf(x)) return "never";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", precision, x);
    return buf;
}

std::string seconds(double t) {
    return std::isinf(t) ? "never" : num(t, 1) + " s";
}
std::string percent(double rate) {
    return num(100.0 * rate, 1) + " %";
}

std::string table(const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows) {
    std::ostringstream o;
    auto line = [&](const std::vector<std::string>& cells) {
        o << '|';
        for (const auto& c : cells) o << ' ' << c << " |";
        o << '\n';
    };
    line(header);
    o << '|';
    for (std::size_t k = 0; k < header.size(); ++k) o << "---|";
    o << '\n';
    for (const auto& r : rows) line(r);
    return o.str();
}
double mean_saving(const RunMetrics& m) {
    double sum = 0;
    for (const auto& f : m.followers) sum += f.saving_rate;
    return m.followers.empty() ? 0.0 : sum / double(m.followers.size());
}

double mean_events(const RunMetrics& m) {
    double sum = 0;
    for (const auto& f : m.followers) sum += double(f.events);
    return m.followers.empty() ? 0.0 : sum / double(m.followers.size());
}

double mean_rmse_z(const RunMetrics& m) {
    double sum = 0;
    for (const auto& f : m.followers) sum += f.rmse_e1_z;
    return m.followers.empty() ? 0.0 : sum / double(m.followers.size());
}

double min_interval(const RunMetrics& m) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& f : m.followers) {
        if (!std::isnan(f.min_interval)) best = std::min(best, f.min_interval);
    }
    return best;
}

std::string outcome(const RunMetrics& m) {
    if (m.status == RunStatus::diverged) return m.divergence;
    return status_name(m.status);
}

}  // namespace shoal::compare
