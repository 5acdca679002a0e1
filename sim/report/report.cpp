// The readable report of a run (`shoal run`): docs/scenario.md section 7's figures, per follower
// for the article's five and as fleet summaries (sim/report/fleet_summary.hpp) for large fleets.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>

#include "sim/report/fleet_summary.hpp"
#include "sim/report/metrics.hpp"

namespace shoal {

namespace {
std::string fmt(const char* f, double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, x);
    return buf;
}
std::string settle_text(double t) {
    if (std::isinf(t)) return "never";
    if (std::isnan(t)) return "-";
    return fmt("%.1f s", t);
}
std::string value_text(double x, const char* f = "%.4f") {
    return std::isfinite(x) ? fmt(f, x) : "-";
}

// The per-follower columns of the report, as fleet summaries for large fleets.
struct Column {
    const char* name;
    double (*of)(const FollowerMetrics&);
    const char* format;
};
const Column kColumns[] = {
    {"events", [](const FollowerMetrics& f) { return double(f.events); }, "%.0f"},
    {"saving rate (%)", [](const FollowerMetrics& f) { return 100.0 * f.saving_rate; }, "%.1f"},
    {"min gap (s)", [](const FollowerMetrics& f) { return f.min_interval; }, "%.2f"},
    {"mean gap (s)", [](const FollowerMetrics& f) { return f.mean_interval; }, "%.2f"},
    {"RMSE e1_z", [](const FollowerMetrics& f) { return f.rmse_e1_z; }, "%.4f"},
    {"RMSE x (m)", [](const FollowerMetrics& f) { return f.rmse_formation[0]; }, "%.4f"},
    {"RMSE y (m)", [](const FollowerMetrics& f) { return f.rmse_formation[1]; }, "%.4f"},
    {"RMSE z (m)", [](const FollowerMetrics& f) { return f.rmse_formation[2]; }, "%.4f"},
};

void summary_row(std::ostringstream& o, const std::string& name, const FleetSummary& s,
                 const char* f) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-34s %10s %10s %10s %10s\n", name.c_str(),
                  value_text(s.min, f).c_str(), value_text(s.median, f).c_str(),
                  value_text(s.p95, f).c_str(), value_text(s.max, f).c_str());
    o << line;
}

// "Worst" is the largest formation error (docs/scenario.md section 10): the steady-state
// |p - o - p0|xyz, or where there is none (a short or diverged run) the RMSE norm.
double formation_badness(const FollowerMetrics& f) {
    if (std::isfinite(f.steady[kFormationPosition])) return f.steady[kFormationPosition];
    const auto& e = f.rmse_formation;
    return std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
}

void fleet_report(std::ostringstream& o, const RunMetrics& r) {
    o << "\nFleet of " << r.followers.size() << " followers\n";
    char head[256];
    std::snprintf(head, sizeof head, "  %-34s %10s %10s %10s %10s\n", "per follower", "min",
                  "median", "p95", "max");
    o << head;
    std::vector<double> values(r.followers.size());
    for (const Column& c : kColumns) {
        for (std::size_t i = 0; i < r.followers.size(); ++i) values[i] = c.of(r.followers[i]);
        summary_row(o, c.name, summarize(values), c.format);
    }
    for (int k = 0; k < kQuantities; ++k) {
        for (std::size_t i = 0; i < r.followers.size(); ++i) {
            // "never" counts as the largest settling time.
            const double t = r.followers[i].settling[k];
            values[i] = std::isinf(t) ? std::numeric_limits<double>::max() : t;
        }
        FleetSummary s = summarize(values);
        for (double* x : {&s.min, &s.median, &s.p95, &s.max}) {
            if (*x == std::numeric_limits<double>::max())
                *x = std::numeric_limits<double>::infinity();
        }
        char line[256];
        std::snprintf(line, sizeof line, "  %-34s %10s %10s %10s %10s\n",
                      (std::string("settling ") + kQuantityNames[k] + " (s)").c_str(),
                      settle_text(s.min).c_str(), settle_text(s.median).c_str(),
                      settle_text(s.p95).c_str(), settle_text(s.max).c_str());
        o << line;
    }
    for (int k = 0; k < kQuantities; ++k) {
        for (std::size_t i = 0; i < r.followers.size(); ++i) values[i] = r.followers[i].steady[k];
        summary_row(o, std::string("steady ") + kQuantityNames[k], summarize(values), "%.5f");
    }
    std::vector<std::size_t> order(r.followers.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const std::size_t worst = std::min<std::size_t>(5, order.size());
    std::partial_sort(order.begin(), order.begin() + long(worst), order.end(),
                      [&](std::size_t a, std::size_t b) {
                          const double x = formation_badness(r.followers[a]),
                                       y = formation_badness(r.followers[b]);
                          if (std::isnan(x) != std::isnan(y)) return std::isnan(y);
                          return x > y || (x == y && a < b);
                      });
    o << "\nWorst " << worst
      << " by formation error (steady |p - o - p0|xyz, m; RMSE norm where none)\n";
    for (std::size_t k = 0; k < worst; ++k) {
        const FollowerMetrics& f = r.followers[order[k]];
        char line[256];
        std::snprintf(line, sizeof line, "  %-10s %10s   events %ld, saving %.1f %%, settling %s\n",
                      f.name.c_str(), value_text(formation_badness(f), "%.5f").c_str(), f.events,
                      100.0 * f.saving_rate, settle_text(f.settling[kFormationPosition]).c_str());
        o << line;
    }
}

void separation_line(std::ostringstream& o, const RunMetrics& r) {
    o << "\nMinimum separation (any two vehicles, leader included): ";
    if (!r.min_separation.found()) {
        o << "-\n";
        return;
    }
    o << fmt("%.3f m", r.min_separation.distance) << " between " << r.min_separation_a << " and "
      << r.min_separation_b << " at t = " << fmt("%.1f s", r.min_separation.time) << "\n";
}
std::string stats_text(const LinkStats& s) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "sent %6ld  delivered %6ld (%5.1f %%)  lost: range %6ld  collision %6ld  "
                  "random %6ld",
                  s.sent, s.delivered, s.sent ? 100.0 * double(s.delivered) / double(s.sent) : 0.0,
                  s.lost_range, s.lost_collision, s.lost_random);
    return line;
}

// The acoustic modem's packets (channel.acoustic): the total, then every link of a small fleet,
// or the ten with the lowest delivery ratio.
void channel_lines(std::ostringstream& o, const RunMetrics& r) {
    o << "\nAcoustic channel (packets per directed link)\n  all " << r.channel.size()
      << " links: " << stats_text(r.channel_total) << "\n";
    std::vector<std::size_t> order(r.channel.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    const bool all = r.followers.size() <= kFleetReportFollowers;
    if (!all) {
        auto ratio = [&](std::size_t k) {
            const LinkStats& s = r.channel[k].stats;
            return s.sent ? double(s.delivered) / double(s.sent) : 1.0;
        };
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t a, std::size_t b) { return ratio(a) < ratio(b); });
        order.resize(std::min<std::size_t>(order.size(), 10));
        o << "  the " << order.size() << " with the lowest delivery ratio:\n";
    }
    for (std::size_t k : order) {
        const auto& l = r.channel[k];
        char name[64];
        std::snprintf(name, sizeof name, "%s -> %s", l.from.c_str(), l.to.c_str());
        o << "  " << std::string(name)
          << std::string(name[0] && std::strlen(name) < 18 ? 18 - std::strlen(name) : 1, ' ')
          << stats_text(l.stats) << "\n";
    }
}

// The water met by the followers (environment.current): per follower for a small fleet, the
// fleet's extremes beyond.
void current_lines(std::ostringstream& o, const RunMetrics& r) {
    o << "\nOcean current at the followers (|v_c| over the samples, m/s)\n";
    if (r.followers.size() <= kFleetReportFollowers) {
        for (const auto& f : r.followers) {
            o << "  " << f.name << ": mean " << value_text(f.current_mean, "%.3f") << ", max "
              << value_text(f.current_max, "%.3f") << "\n";
        }
        return;
    }
    double low = std::numeric_limits<double>::infinity(), high = 0, sum = 0;
    for (const auto& f : r.followers) {
        low = std::min(low, f.current_mean);
        high = std::max(high, f.current_max);
        sum += f.current_mean;
    }
    o << "  mean over the fleet " << fmt("%.3f", sum / double(r.followers.size()))
      << ", lowest follower mean " << fmt("%.3f", low) << ", largest " << fmt("%.3f", high) << "\n";
}
// The timeline's faults: per action, who it cut off and for how long, and the recovery once
// followers were reconnected (sim/report/timeline_metrics.hpp).
void timeline_lines(std::ostringstream& o, const RunMetrics& r) {
    if (r.actions.empty()) return;
    o << "\nTimeline (peak: the largest |p - o - p0|xyz of a follower the leader reaches until the "
         "next action; recovery: until they all stayed within tolerance)\n";
    constexpr std::size_t kListed = 6;
    for (const auto& a : r.actions) {
        o << "  " << fmt("t = %7.1f s", a.t) << "  timeline[" << a.index << "] " << a.action
          << "; peak " << value_text(a.peak_error, "%.3f m");
        if (!a.cut_off.empty()) {
            o << "; cut off:";
            for (std::size_t k = 0; k < std::min(kListed, a.cut_off.size()); ++k)
                o << " " << a.cut_off[k] << " " << fmt("%.1f s", a.cut_off_for[k]);
            if (a.cut_off.size() > kListed) o << " and " << a.cut_off.size() - kListed << " more";
        }
        if (!a.restored.empty()) o << "; back in reach: " << a.restored.size();
        if (a.watched) {
            o << "; recovery "
              << (a.recovery ? fmt("%.1f s", *a.recovery) : std::string("not by the end"));
        }
        o << "\n";
    }
}

}  // namespace

std::string format_report(const RunMetrics& r) {
    std::ostringstream o;
    o << "shoal run: " << r.mission << " - " << status_name(r.status)
      << " at t = " << fmt("%.2f", r.t_end) << " s\n";
    if (!r.divergence.empty()) o << "  " << r.divergence << "\n";
    for (const auto& w : r.warnings) o << "  warning: " << w << "\n";
    const bool fleet = r.followers.size() > kFleetReportFollowers;
    if (fleet) {
        fleet_report(o, r);
    } else {
        o << "\nEvents and saving rates\n";
        o << "  follower   events  samples  saving   min gap  mean gap   RMSE e1_z   RMSE x/y/z "
             "(m)\n";
        for (const auto& f : r.followers) {
            char line[256];
            std::snprintf(
                line, sizeof line, "  %-8s %8ld %8ld %6.1f %%  %8s  %8s  %10s   %s / %s / %s\n",
                f.name.c_str(), f.events, f.samples, 100.0 * f.saving_rate,
                value_text(f.min_interval, "%.2f s").c_str(),
                value_text(f.mean_interval, "%.2f s").c_str(), value_text(f.rmse_e1_z).c_str(),
                value_text(f.rmse_formation[0]).c_str(), value_text(f.rmse_formation[1]).c_str(),
                value_text(f.rmse_formation[2]).c_str());
            o << line;
        }
    }
    const std::array<const char*, kQuantities> label = {
        "FxTDO  |d^ - d|inf <= tol", "FxTSO  |p^ - p0|inf <= tol", "FxTSO  |v^ - v0|inf <= tol",
        "formation |p - o - p0|xyz", "formation |p - p0|theta,psi"};
    const std::array<double, kQuantities> bound = {r.bounds.T_d, r.bounds.T_e, r.bounds.T_e,
                                                   r.bounds.T_s, r.bounds.T_s};
    const std::array<const char*, kQuantities> bound_name = {"T_d", "T_e", "T_e", "T_s", "T_s"};
    const std::array<const char*, kQuantities> article = {"~13 s", "~10 s", "~10 s", "~60 s",
                                                          "~60 s"};
    // The window as the run had it: a run shorter than the window settles within its length.
    const std::string window = r.window_end < r.t_end ? "[0, " + fmt("%g", r.window_end) + ")"
                                                      : "[0, " + fmt("%g", r.t_end) + "]";
    o << "\nSettling (window " << window << " s; worst follower) beside the theorem bounds\n";
    // Per follower only for small fleets; large ones have the summaries above.
    for (int k = 0; k < kQuantities; ++k) {
        char line[256];
        std::snprintf(line, sizeof line, "  %-30s %9s   %s = %6.1f s   article: %s%s", label[k],
                      settle_text(r.settling[k]).c_str(), bound_name[k], bound[k], article[k],
                      fleet ? "" : "   per follower:");
        o << line;
        if (!fleet) {
            for (const auto& f : r.followers) o << ' ' << settle_text(f.settling[k]);
        }
        o << '\n';
    }
    o << "\nSteady state (mean over [" << fmt("%g", r.steady_from) << ", " << fmt("%g", r.t_end)
      << "] s; worst follower)\n";
    for (int k = 0; k < kQuantities; ++k) {
        o << "  " << kQuantityNames[k] << ": " << value_text(r.steady[k], "%.5f") << '\n';
    }
    separation_line(o, r);
    if (r.current) current_lines(o, r);
    if (r.acoustic) channel_lines(o, r);
    timeline_lines(o, r);
    o << "\nGraph: lambda2(sym L) = " << fmt("%.4f", r.bounds.lambda2)
      << ", lambda_min(sym(L+R)) = " << fmt("%.4f", r.bounds.lambda_min) << "\n";
    return o.str();
}

}  // namespace shoal
