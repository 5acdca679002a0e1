#include "study/sweep_run.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "sim/io/durable_file.hpp"
#include "sim/io/file_rules.hpp"
#include "sim/mission/mission_json.hpp"
#include "study/process.hpp"
#include "study/sweep_journal.hpp"
#include "study/sweep_progress.hpp"
#include "study/sweep_row.hpp"

namespace shoal {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A sweep's manifest: a truncated or hand-edited one is named, with what to do.
json read_manifest(const fs::path& path) {
    const std::string text = read_regular_file(path.string(), kMaxTableFileBytes, "sweep manifest");
    try {
        return json::parse(text);
    } catch (const json::exception& e) {
        throw SweepError(path.string() + ": not a whole sweep manifest (" + e.what() +
                         "); the sweep in that folder cannot be resumed or merged: run it again "
                         "into a new folder");
    }
}

std::string read_table(const fs::path& path) {
    return read_regular_file(path.string(), kMaxTableFileBytes, "sweep table");
}

// The run index that begins a row of runs.csv or timing.csv ("17,..."). Refuses anything else,
// naming the file and the line.
long row_index(const std::string& line, const fs::path& file, long line_number) {
    long index = -1;
    const auto [end, ec] = std::from_chars(line.data(), line.data() + line.size(), index);
    if (ec != std::errc() || index < 0 || end == line.data() + line.size() || *end != ',') {
        throw SweepError(file.string() + " line " + std::to_string(line_number) +
                         ": not a row of this sweep (a run index and its values), got \"" +
                         line.substr(0, 60) + (line.size() > 60 ? "...\"" : "\""));
    }
    return index;
}

double row_wall_seconds(const std::string& line, const fs::path& file, long line_number) {
    const std::size_t comma = line.find(',');
    double wall = 0;
    const char* begin = line.data() + comma + 1;
    const auto [end, ec] = std::from_chars(begin, line.data() + line.size(), wall);
    if (ec != std::errc() || end != line.data() + line.size() || !(wall >= 0))
        throw SweepError(file.string() + " line " + std::to_string(line_number) +
                         ": a run's wall time must be a non-negative number, got \"" +
                         line.substr(comma + 1, 60) + "\"");
    return wall;
}

const char* kind_name(AxisKind k) {
    switch (k) {
        case AxisKind::list:
            return "values";
        case AxisKind::linspace:
            return "linspace";
        case AxisKind::logspace:
            return "logspace";
        case AxisKind::range:
            return "range";
    }
    return "values";
}

const char* sampler_name(SamplerKind k) {
    switch (k) {
        case SamplerKind::grid:
            return "grid";
        case SamplerKind::random:
            return "random";
        case SamplerKind::latin_hypercube:
            return "latin-hypercube";
    }
    return "grid";
}

// What identifies the sweep's results: the spec as written, the base mission it expands over,
// the columns. Folders with the same fingerprint and build hold rows of the same sweep.
std::string fingerprint(const SweepSpec& spec) {
    json j = {{"spec", spec.source}, {"base", spec.base}, {"header", row_header(spec)}};
    j["spec"].erase("description");
    return hex64(fnv1a(j.dump()));
}

// Runs `work(k)` for k in [0, count) on `jobs` threads; the first exception is rethrown.
template <class Work>
void parallel_for(long count, int jobs, Work work) {
    std::atomic<long> next{0};
    std::exception_ptr failure;
    std::mutex m;
    auto body = [&] {
        for (long k = next++; k < count; k = next++) {
            try {
                work(k);
            } catch (...) {
                const std::lock_guard<std::mutex> lock(m);
                if (!failure) failure = std::current_exception();
                next = count;
            }
        }
    };
    std::vector<std::thread> pool;
    for (int j = 1; j < jobs; ++j) pool.emplace_back(body);
    body();
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
}

// Every point is checked before the first run; a refusal names the point (SweepError), unless
// the spec records invalid points as rows ("invalid": "record").
std::map<long, std::string> validate_points(const SweepSpec& spec,
                                            const std::vector<SweepPoint>& points, int jobs) {
    std::vector<std::string> reasons(points.size());
    std::vector<char> bad(points.size(), 0);
    parallel_for(static_cast<long>(points.size()), jobs, [&](long k) {
        try {
            point_mission(spec, points[k]);
        } catch (const SweepError& e) {
            if (!spec.record_invalid) throw;
            reasons[k] = e.what();
            bad[k] = 1;
        }
    });
    std::map<long, std::string> invalid;
    for (std::size_t k = 0; k < points.size(); ++k) {
        if (bad[k]) invalid[points[k].index] = reasons[k];
    }
    return invalid;
}

PointOutcome run_point(const SweepSpec& spec, const SweepPoint& p,
                       const std::map<long, std::string>& invalid, Mission& mission) {
    PointOutcome o;
    if (const auto it = invalid.find(p.index); it != invalid.end()) {
        o.invalid_reason = it->second;
        return o;
    }
    mission = point_mission(spec, p);
    try {
        o.result = run_mission(mission);
        o.mission = &mission;
    } catch (const std::exception& e) {  // e.g. an expression the model cannot compile
        o.invalid_reason = "point " + std::to_string(p.index) + ": " + e.what();
    }
    return o;
}

bool failed(const PointOutcome& o) {
    return !o.mission || o.result.metrics.status != RunStatus::finished;
}

// Counts the rows by their status column.
void count_statuses(const std::string& header, const std::map<long, JournalEntry>& rows,
                    SweepOutcome& out) {
    const auto names = split_csv_row(header);
    const std::size_t field =
        static_cast<std::size_t>(std::find(names.begin(), names.end(), "status") - names.begin());
    for (const auto& [k, e] : rows) {
        const auto cells = split_csv_row(e.row);
        const std::string status = field < cells.size() ? cells[field] : "";
        if (status == "finished") ++out.finished;
        if (status == "diverged") ++out.diverged;
        if (status == "invalid") ++out.invalid;
    }
}

// runs.csv and timing.csv from the rows, sorted by index.
void write_tables(const fs::path& dir, const std::string& header,
                  const std::map<long, JournalEntry>& rows, SweepOutcome& out) {
    std::string runs = header + "\n", timing = "index,wall_seconds\n";
    for (const auto& [index, e] : rows) {
        runs += e.row + "\n";
        char wall[32];
        std::snprintf(wall, sizeof wall, "%.6f", e.wall_seconds);
        timing += std::to_string(index) + "," + wall + "\n";
    }
    write_file_durably((dir / "runs.csv").string(), runs);
    write_file_durably((dir / "timing.csv").string(), timing);
    out.files.push_back("runs.csv");
    out.files.push_back("timing.csv");
}

void draw_report(const fs::path& dir, const SweepOptions& o, SweepOutcome& out) {
    if (o.report_script.empty()) return;
    run_process_checked({"/usr/bin/python3", o.report_script, dir.string()},
                        "writing the sweep report");
    out.files.push_back("report.md");
}

// Fault injection for the resume test (tests/scripts/sweep-determinism.sh): with
// SHOAL_SWEEP_KILL_AFTER=N the process SIGKILLs itself once it has committed N runs, which is
// what `kill -9` does at that moment, without depending on timing.
long kill_after() {
    const char* text = std::getenv("SHOAL_SWEEP_KILL_AFTER");
    return text ? std::atol(text) : 0;
}

bool is_empty_dir(const fs::path& dir) {
    return !fs::exists(dir) || (fs::is_directory(dir) && fs::is_empty(dir));
}

}  // namespace

json sweep_manifest(const SweepSpec& spec, long points, const SweepOptions& o) {
    json axes = json::array();
    for (const auto& a : spec.axes) {
        json ax = {{"name", a.name},
                   {"path", a.path.empty() ? json(nullptr) : json(a.path)},
                   {"kind", kind_name(a.kind)},
                   {"values", a.values}};
        if (a.kind == AxisKind::linspace || a.kind == AxisKind::logspace)
            ax["interval"] = {a.from, a.to};
        // A random seed (the mission's, a generator's, the scatter's) orders nothing: the report
        // leaves it out of its correlations.
        const bool seed_path =
            a.path == "seed" ||
            (a.path.size() > 5 && a.path.compare(a.path.size() - 5, 5, ".seed") == 0);
        ax["seed"] = a.scatter || seed_path;
        axes.push_back(ax);
    }
    json set = json::object();
    for (const auto& [path, value] : spec.set) set[path] = value;
    json sampler = {{"kind", sampler_name(spec.sampler.kind)}};
    if (spec.sampler.kind != SamplerKind::grid) {
        sampler["count"] = spec.sampler.count;
        sampler["seed"] = spec.sampler.seed;
    }
    return {
        {"shoal", {{"version", o.version}, {"commit", o.commit}}},
        {"name", spec.name},
        {"description", spec.description},
        {"spec_file", spec.file},
        {"spec", spec.source},
        {"base_file", spec.base_file},
        {"base", spec.base},
        {"t_end", spec.t_end ? json(*spec.t_end) : json(nullptr)},
        {"sampler", sampler},
        {"axes", axes},
        {"set", set},
        {"invalid", spec.record_invalid ? "record" : "refuse"},
        {"points", points},
        {"columns", row_header(spec)},
        {"report", spec.report},
        {"fingerprint", fingerprint(spec)},
        {"shard", o.shards > 1 ? json({{"index", o.shard}, {"count", o.shards}}) : json(nullptr)}};
}

SweepOutcome run_sweep(const SweepSpec& spec, const SweepOptions& o, SweepCluster& cluster) {
    if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards) {
        throw SweepError("--shard " + std::to_string(o.shard) + "/" + std::to_string(o.shards) +
                         ": I must be in [0, K) and K >= 1");
    }
    if (o.jobs < 0 || o.jobs > kMaxSweepJobs) {
        throw SweepError("--jobs " + std::to_string(o.jobs) + ": at most " +
                         std::to_string(kMaxSweepJobs) + " parallel runs in one process");
    }
    const std::vector<SweepPoint> all = expand_points(spec);
    std::vector<SweepPoint> points;
    for (const auto& p : all) {
        if (p.index % o.shards == o.shard) points.push_back(p);
    }
    const int jobs = std::max(1, o.jobs);
    const std::map<long, std::string> invalid = validate_points(spec, all, jobs);

    const fs::path dir(o.out_dir);
    const json manifest = sweep_manifest(spec, static_cast<long>(all.size()), o);
    if (o.resume) {
        if (!fs::exists(dir / "sweep.json"))
            throw SweepError(o.out_dir + ": --resume, but no sweep.json here to resume");
        const json old = read_manifest(dir / "sweep.json");
        if (old.value("fingerprint", "") != manifest["fingerprint"] ||
            old.value("shard", json()) != manifest["shard"]) {
            throw SweepError(o.out_dir + ": holds another sweep (or another shard) than " +
                             spec.file + "; resume it with its own spec, or choose another --out");
        }
    } else if (!is_empty_dir(dir)) {
        throw SweepError(o.out_dir +
                         ": not empty; --resume completes the sweep there, or choose a new folder");
    }
    std::map<long, JournalEntry> done = read_journals(dir);
    std::vector<const SweepPoint*> pending;
    for (const auto& p : points) {
        if (!done.count(p.index)) pending.push_back(&p);
    }
    cluster.barrier();  // every rank has read the same journals before anyone writes
    if (cluster.rank() == 0) {
        fs::create_directories(dir);
        write_file_durably((dir / "sweep.json").string(), manifest.dump(2) + "\n");
    }
    cluster.barrier();

    SweepOutcome out;
    out.points = static_cast<long>(points.size());
    out.whole = o.shards == 1;
    const long already = out.points - static_cast<long>(pending.size());
    SweepProgress progress(out.points, already, o.progress_terminal);
    {
        JournalWriter journal(dir, cluster.writer());
        std::atomic<long> ran{0};
        const long kill_at = kill_after();
        auto worker = [&] {
            for (long k = cluster.take(); k < static_cast<long>(pending.size());
                 k = cluster.take()) {
                const SweepPoint& p = *pending[k];
                Mission mission;
                const auto start = std::chrono::steady_clock::now();
                const PointOutcome outcome = run_point(spec, p, invalid, mission);
                const std::string row = format_row(spec, p, outcome);
                const double wall =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                journal.append({p.index, row, wall});
                if (++ran == kill_at) std::raise(SIGKILL);
                const SweepTally t = cluster.finished(failed(outcome));
                if (o.progress && cluster.rank() == 0)
                    progress.update(already + t.done, t.failures);
            }
        };
        std::vector<std::thread> pool;
        std::exception_ptr failure;
        std::mutex m;
        for (int j = 0; j < jobs; ++j) {
            pool.emplace_back([&] {
                try {
                    worker();
                } catch (...) {
                    const std::lock_guard<std::mutex> lock(m);
                    if (!failure) failure = std::current_exception();
                }
            });
        }
        for (auto& t : pool) t.join();
        if (failure) std::rethrow_exception(failure);
        journal.sync();
        out.ran = static_cast<long>(pending.size());  // by every process together
    }
    cluster.barrier();  // every rank's journal is complete
    if (cluster.rank() != 0) return out;

    done = read_journals(dir);
    std::map<long, JournalEntry> rows;
    for (const auto& p : points) {
        const auto it = done.find(p.index);
        if (it == done.end())
            throw std::runtime_error(o.out_dir + ": run " + std::to_string(p.index) +
                                     " has no row");
        rows.emplace(p.index, it->second);
    }
    count_statuses(row_header(spec), rows, out);
    if (o.progress) progress.finish(out.points, out.diverged + out.invalid);
    write_tables(dir, row_header(spec), rows, out);
    out.files.push_back("sweep.json");
    if (out.whole) draw_report(dir, o, out);
    return out;
}

SweepOutcome merge_sweeps(const std::vector<std::string>& dirs, const SweepOptions& o) {
    if (dirs.empty()) throw SweepError("merge: name the shard folders to merge");
    json first;
    std::map<long, JournalEntry> rows;
    std::string header;
    long points = 0;
    for (const auto& d : dirs) {
        const fs::path dir(d);
        if (!fs::exists(dir / "sweep.json") || !fs::exists(dir / "runs.csv")) {
            throw SweepError(
                d + ": no sweep.json and runs.csv (an unfinished shard? --resume it first)");
        }
        const json m = read_manifest(dir / "sweep.json");
        if (first.is_null()) {
            first = m;
            header = m.at("columns").get<std::string>();
            points = m.at("points").get<long>();
        } else if (m.value("fingerprint", "") != first.value("fingerprint", "")) {
            throw SweepError(d + ": comes from another spec than " + dirs.front() +
                             " (fingerprint " + m.value("fingerprint", "?") + " vs " +
                             first.value("fingerprint", "?") + ")");
        } else if (m.at("shoal") != first.at("shoal")) {
            throw SweepError(d + ": made by another shoal build (" + m.at("shoal").dump() + " vs " +
                             first.at("shoal").dump() + ")");
        }
        const std::string runs = read_table(dir / "runs.csv");
        std::map<long, double> wall;
        const std::string timing =
            fs::exists(dir / "timing.csv") ? read_table(dir / "timing.csv") : "";
        long line_number = 1;
        for (std::size_t s = timing.find('\n') + 1, e;
             s < timing.size() && (e = timing.find('\n', s)) != std::string::npos; s = e + 1) {
            const std::string line = timing.substr(s, e - s);
            ++line_number;
            if (line.empty()) continue;
            const long index = row_index(line, dir / "timing.csv", line_number);
            wall[index] = row_wall_seconds(line, dir / "timing.csv", line_number);
        }
        if (runs.compare(0, header.size() + 1, header + "\n") != 0)
            throw SweepError(d + "/runs.csv: not this sweep's header");
        line_number = 1;
        for (std::size_t s = header.size() + 1, e;
             s < runs.size() && (e = runs.find('\n', s)) != std::string::npos; s = e + 1) {
            JournalEntry entry;
            entry.row = runs.substr(s, e - s);
            ++line_number;
            if (entry.row.empty()) continue;
            entry.index = row_index(entry.row, dir / "runs.csv", line_number);
            entry.wall_seconds = wall.count(entry.index) ? wall[entry.index] : 0.0;
            const auto [it, added] = rows.emplace(entry.index, entry);
            if (!added && it->second.row != entry.row) {
                throw SweepError(d + ": run " + std::to_string(entry.index) +
                                 " differs from the same run in another folder");
            }
        }
    }
    for (long k = 0; k < points; ++k) {
        if (!rows.count(k)) {
            throw SweepError("merge: run " + std::to_string(k) + " of " + std::to_string(points) +
                             " is in none of the folders (a shard missing or unfinished?)");
        }
    }
    if (static_cast<long>(rows.size()) != points)
        throw SweepError("merge: rows beyond the sweep's " + std::to_string(points) + " points");
    const fs::path dir(o.out_dir);
    if (!is_empty_dir(dir)) throw SweepError(o.out_dir + ": not empty; merge into a new folder");
    fs::create_directories(dir);
    first["shard"] = nullptr;
    first["merged_from"] = dirs;
    write_file_durably((dir / "sweep.json").string(), first.dump(2) + "\n");
    SweepOutcome out;
    out.points = points;
    out.whole = true;
    count_statuses(header, rows, out);
    write_tables(dir, header, rows, out);
    out.files.push_back("sweep.json");
    draw_report(dir, o, out);
    return out;
}

OnlyRun run_only(const SweepSpec& spec, long index, const std::string& out_dir) {
    const std::vector<SweepPoint> points = expand_points(spec);
    if (index < 0 || index >= static_cast<long>(points.size())) {
        throw SweepError("--only " + std::to_string(index) + ": the sweep has points 0.." +
                         std::to_string(points.size() - 1));
    }
    const SweepPoint& p = points[index];
    OnlyRun r;
    r.dir = (fs::path(out_dir) / ("point-" + std::to_string(index))).string();
    fs::create_directories(r.dir);
    r.header = row_header(spec);
    PointOutcome outcome;
    try {
        r.mission = point_mission(spec, p);
    } catch (const SweepError& e) {
        if (!spec.record_invalid) throw;
        outcome.invalid_reason = e.what();
        r.row = format_row(spec, p, outcome);
        write_file_durably((fs::path(r.dir) / "row.csv").string(), r.header + "\n" + r.row + "\n");
        return r;
    }
    save_mission_file(r.mission, (fs::path(r.dir) / "mission.json").string());
    check_write_target((fs::path(r.dir) / "timeseries.csv").string());
    std::ofstream csv(fs::path(r.dir) / "timeseries.csv");
    RunOptions ro;
    ro.timeseries = &csv;
    r.result = run_mission(r.mission, ro);
    r.ran = true;
    if (!csv) throw std::runtime_error("cannot write " + r.dir + "/timeseries.csv");
    outcome.mission = &r.mission;
    outcome.result = r.result;
    r.row = format_row(spec, p, outcome);
    write_file_durably((fs::path(r.dir) / "metrics.json").string(),
                       metrics_to_json(r.result.metrics).dump(2) + "\n");
    write_file_durably((fs::path(r.dir) / "row.csv").string(), r.header + "\n" + r.row + "\n");
    return r;
}

}  // namespace shoal
