#include "study/sweep_row.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>

namespace shoal {

namespace {

std::string cell_text(double x) {
    if (std::isnan(x)) return "";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest round-trip form
    return std::string(buf, r.ptr);
}
std::string time_text(double t) {
    return std::isinf(t) && t > 0 ? "never" : cell_text(t);
}

const RunMetrics& metrics(const PointOutcome& o) {
    return o.result.metrics;
}

// Over the followers: mean, min, max of a per-follower figure.
std::array<double, 3> spread(const PointOutcome& o,
                             const std::function<double(const FollowerMetrics&)>& f) {
    const auto& fs = metrics(o).followers;
    if (fs.empty()) return {NAN, NAN, NAN};
    double sum = 0, lo = INFINITY, hi = -INFINITY;
    for (const auto& x : fs) {
        const double v = f(x);
        sum += v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    return {sum / double(fs.size()), lo, hi};
}

bool diverged(const PointOutcome& o) {
    return o.mission && metrics(o).status == RunStatus::diverged;
}

struct Column {
    RowColumn head;
    std::function<std::string(const PointOutcome&)> value;  // called for run points only
};

std::vector<Column> make_columns() {
    std::vector<Column> c;
    c.push_back({{"status",
                  "finished, diverged or invalid (refused by validation; the spec said "
                  "\"invalid\": \"record\")"},
                 [](const PointOutcome& o) { return status_name(metrics(o).status); }});
    c.push_back(
        {{"detail", "where it diverged, or why the point is invalid"}, [](const PointOutcome& o) {
             if (!diverged(o)) return std::string();
             const Divergence& d = o.result.divergence;
             const auto& fs = o.mission->vehicles.followers;
             const std::string who =
                 d.vehicle >= 0 && d.vehicle < int(fs.size()) ? fs[d.vehicle].name + " " : "";
             char text[96];  // for reading; diverged_t holds the exact time
             std::snprintf(text, sizeof text, "t = %.2f s: %s%s = %.6g", d.time, who.c_str(),
                           d.quantity.c_str(), d.value);
             return std::string(text);
         }});
    c.push_back({{"diverged_t", "time of the divergence, s"}, [](const PointOutcome& o) {
                     return diverged(o) ? cell_text(o.result.divergence.time) : "";
                 }});
    c.push_back({{"diverged_vehicle", "the follower that diverged"}, [](const PointOutcome& o) {
                     const int v = o.result.divergence.vehicle;
                     const auto& fs = o.mission->vehicles.followers;
                     return diverged(o) && v >= 0 && v < int(fs.size()) ? fs[v].name
                                                                        : std::string();
                 }});
    c.push_back(
        {{"diverged_quantity", "the quantity that left its range (theta, U, p_hat, ...)"},
         [](const PointOutcome& o) { return diverged(o) ? o.result.divergence.quantity : ""; }});
    c.push_back({{"t_end", "simulated time reached, s"},
                 [](const PointOutcome& o) { return cell_text(metrics(o).t_end); }});
    const char* stat[3] = {"mean", "min", "max"};
    for (int k = 0; k < 3; ++k) {
        c.push_back({{std::string("events_") + stat[k], "events per follower over the followers"},
                     [k](const PointOutcome& o) {
                         return cell_text(spread(o, [](auto& f) { return double(f.events); })[k]);
                     }});
    }
    for (int k = 0; k < 3; ++k) {
        c.push_back({{std::string("saving_") + stat[k],
                      "saving rate 1 - events / samples over the followers"},
                     [k](const PointOutcome& o) {
                         return cell_text(spread(o, [](auto& f) { return f.saving_rate; })[k]);
                     }});
    }
    for (int q = 0; q < kQuantities; ++q) {
        c.push_back(
            {{std::string("settling_") + kQuantityNames[q],
              "settling time of the worst follower in the window, s; never if it did not settle"},
             [q](const PointOutcome& o) { return time_text(metrics(o).settling[q]); }});
    }
    for (int q = 0; q < kQuantities; ++q) {
        c.push_back({{std::string("steady_") + kQuantityNames[q],
                      "steady-state error of the worst follower (mean over the steady window)"},
                     [q](const PointOutcome& o) { return cell_text(metrics(o).steady[q]); }});
    }
    // Where the engine found two vehicles with finite positions (sim/engine/separation.hpp), else
    // empty.
    c.push_back({{"min_separation", "smallest distance between any two vehicles over the run, m"},
                 [](const PointOutcome& o) {
                     const Separation& s = metrics(o).min_separation;
                     return s.found() ? cell_text(s.distance) : "";
                 }});
    c.push_back({{"min_separation_pair", "the two vehicles at that distance (a b)"},
                 [](const PointOutcome& o) {
                     const RunMetrics& r = metrics(o);
                     return r.min_separation.found() ? r.min_separation_a + " " + r.min_separation_b
                                                     : std::string();
                 }});
    c.push_back({{"min_separation_t", "when, s"}, [](const PointOutcome& o) {
                     const Separation& s = metrics(o).min_separation;
                     return s.found() ? cell_text(s.time) : "";
                 }});
    c.push_back({{"rmse_e1_z_mean", "RMSE of e1's z component, mean over the followers"},
                 [](const PointOutcome& o) {
                     return cell_text(spread(o, [](auto& f) { return f.rmse_e1_z; })[0]);
                 }});
    return c;
}

const std::vector<Column>& columns() {
    static const std::vector<Column> cols = make_columns();
    return cols;
}

bool seed_is_axis(const SweepSpec& spec) {
    return std::any_of(spec.axes.begin(), spec.axes.end(),
                       [](const SweepAxis& a) { return a.name == "seed" && a.path == "seed"; });
}

}  // namespace

const std::vector<RowColumn>& row_columns() {
    static const std::vector<RowColumn> heads = [] {
        std::vector<RowColumn> h;
        for (const auto& c : columns()) h.push_back(c.head);
        return h;
    }();
    return heads;
}

bool is_row_column(const std::string& name) {
    if (name == "index" || name == "seed") return true;
    for (const auto& c : row_columns()) {
        if (name == c.name) return true;
    }
    return false;
}

std::string csv_field(const std::string& text) {
    if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
    std::string q = "\"";
    for (char ch : text) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
}

std::vector<std::string> split_csv_row(const std::string& row) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (std::size_t k = 0; k < row.size(); ++k) {
        const char c = row[k];
        if (quoted && c == '"' && k + 1 < row.size() && row[k + 1] == '"') {
            cells.back() += '"';
            ++k;
        } else if (c == '"') {
            quoted = !quoted;
        } else if (c == ',' && !quoted) {
            cells.emplace_back();
        } else {
            cells.back() += c;
        }
    }
    return cells;
}

std::string row_header(const SweepSpec& spec) {
    std::string h = "index";
    for (const auto& a : spec.axes) (h += ',') += a.name;
    if (!seed_is_axis(spec)) h += ",seed";
    for (const auto& c : columns()) (h += ',') += c.head.name;
    return h;
}

std::string format_row(const SweepSpec& spec, const SweepPoint& point,
                       const PointOutcome& outcome) {
    std::string r = std::to_string(point.index);
    for (const auto& v : point.values) (r += ',') += csv_field(value_text(v));
    if (!seed_is_axis(spec)) {
        const nlohmann::json doc = point_mission_json(spec, point);
        (r += ',') += csv_field(value_text(doc.value("seed", nlohmann::json(nullptr))));
    }
    for (const auto& c : columns()) {
        std::string cell;
        if (outcome.mission) {
            cell = c.value(outcome);
        } else if (c.head.name == "status") {
            cell = "invalid";
        } else if (c.head.name == "detail") {
            cell = outcome.invalid_reason;
        }
        for (char& ch : cell) {
            if (ch == '\n' || ch == '\r' || ch == '\t')
                ch = ' ';  // one line per row, no tabs (the journal's separator)
        }
        (r += ',') += csv_field(cell);
    }
    return r;
}

}  // namespace shoal
