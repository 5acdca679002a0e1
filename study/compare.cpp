#include "study/compare.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sim/io/file_rules.hpp"
#include "sim/live/run.hpp"
#include "sim/mission/mission_json.hpp"
#include "study/compare_report.hpp"

namespace shoal {

namespace fs = std::filesystem;
using compare::num;
using compare::outcome;
using compare::table;

namespace {

// Runs whose time series the figures read (scripts/figures.py).
const std::set<std::string> kTimeseriesRuns = {"paper",
                                               "paper-topology-b-noise",
                                               "variants/paper-fsmc",
                                               "variants/paper-fxetc-topology-b-noise",
                                               "variants/paper-do",
                                               "variants/paper-eso"};

void write_text(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    check_write_target(path.string());
    std::ofstream out(path);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

std::vector<VariantRun> find_variants(const std::string& missions_dir) {
    std::vector<VariantRun> runs;
    const fs::path root(missions_dir);
    if (!fs::is_directory(root)) throw std::runtime_error("no missions folder at " + missions_dir);
    // timeline_only: the scenario folders, whose missions the report's timeline section reads;
    // one without a timeline (a fleet-1000 survey: minutes of CPU) has nothing to show there.
    auto add_folder = [&](const fs::path& folder, bool timeline_only = false) {
        if (!fs::is_directory(folder)) return;
        for (const auto& entry : fs::directory_iterator(folder)) {
            if (entry.path().extension() != ".json") continue;
            if (timeline_only && load_mission_file(entry.path().string()).timeline.empty())
                continue;
            std::string id = fs::relative(entry.path(), root).replace_extension().generic_string();
            runs.push_back({id, entry.path().string(), kTimeseriesRuns.count(id) > 0, {}, 0});
        }
    };
    add_folder(root);
    for (const char* sub : {"variants", "ablation", "sweep"}) add_folder(root / sub);
    for (const char* sub : {"faults", "survey"}) add_folder(root / sub, true);
    std::sort(runs.begin(), runs.end(),
              [](const VariantRun& a, const VariantRun& b) { return a.id < b.id; });
    return runs;
}

const std::vector<std::string>& figure_files() {
    static const std::vector<std::string> files = {
        "figures/fig02_topology_a.png",
        "figures/fig15_topology_b.png",
        "figures/fig03_disturbance_estimates.png",
        "figures/fig04_estimation_errors.png",
        "figures/fig05_leader_position_estimate.png",
        "figures/fig06_leader_velocity_estimate.png",
        "figures/fig07_trajectories.png",
        "figures/fig08_position_errors.png",
        "figures/fig09_angle_errors.png",
        "figures/fig10_velocity_errors.png",
        "figures/fig11_angular_velocity_errors.png",
        "figures/fig12_control_inputs.png",
        "figures/fig13_inter_event_intervals.png",
        "figures/fig14_tradeoff.png",
        "figures/fig16_position_errors_b_noise.png",
        "figures/fig17_angle_errors_b_noise.png",
        "figures/fig18_velocity_errors_b_noise.png",
        "figures/fig19_angular_velocity_errors_b_noise.png"};
    return files;
}

CompareResult run_compare(const CompareOptions& opt) {
    CompareResult result;
    result.runs = find_variants(opt.missions_dir);
    std::vector<Mission> missions;
    for (const auto& run : result.runs)
        missions.push_back(load_mission_file(run.file));  // refuse before running

    const fs::path out(opt.out_dir);
    fs::create_directories(out);
    const int jobs = opt.jobs > 0
                         ? opt.jobs
                         : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    std::atomic<std::size_t> next{0};
    std::mutex log_mutex;
    std::exception_ptr failure;
    std::size_t done = 0;
    auto worker = [&] {
        for (std::size_t k = next++; k < result.runs.size(); k = next++) {
            VariantRun& run = result.runs[k];
            try {
                RunOptions ro;
                ro.t_end = opt.t_end;
                std::ofstream csv;
                const fs::path dir = out / "runs" / run.id;
                fs::create_directories(dir);
                if (run.timeseries) {
                    check_write_target((dir / "timeseries.csv").string());
                    csv.open(dir / "timeseries.csv");
                    ro.timeseries = &csv;
                }
                const auto start = std::chrono::steady_clock::now();
                const RunResult rr = run_mission(missions[k], ro);
                run.wall_seconds =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                run.metrics = rr.metrics;
                write_text(dir / "metrics.json", metrics_to_json(rr.metrics).dump(2) + "\n");
                if (csv.is_open() && !csv)
                    throw std::runtime_error("cannot write " + (dir / "timeseries.csv").string());
                const std::lock_guard<std::mutex> lock(log_mutex);
                ++done;
                if (opt.log) {
                    char line[512];
                    std::snprintf(line, sizeof line, "[%2zu/%zu] %-40s %-9s %.2f s", done,
                                  result.runs.size(), run.id.c_str(),
                                  status_name(run.metrics.status).c_str(), run.wall_seconds);
                    opt.log(line);
                }
            } catch (...) {
                const std::lock_guard<std::mutex> lock(log_mutex);
                if (!failure) failure = std::current_exception();
            }
        }
    };
    std::vector<std::thread> pool;
    for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);

    for (const auto& run : result.runs) {
        result.files.push_back("runs/" + run.id + "/metrics.json");
        if (run.timeseries) result.files.push_back("runs/" + run.id + "/timeseries.csv");
    }

    nlohmann::json summary = nlohmann::json::object();
    for (const auto& run : result.runs) {
        summary[run.id] = metrics_to_json(run.metrics);
        summary[run.id]["wall_seconds"] = run.wall_seconds;
        summary[run.id]["file"] = fs::relative(run.file, opt.missions_dir).generic_string();
    }
    write_text(out / "summary.json", summary.dump(2) + "\n");
    result.files.push_back("summary.json");

    const compare::Suite suite(result.runs);
    compare::Report report;
    compare::literal(suite, report);
    compare::table3(suite, report);
    compare::table4(suite, report);
    compare::observers(suite, report);
    compare::leader_observer(suite, report);
    compare::formation(suite, report);
    compare::tradeoff(suite, report);
    compare::compensation(suite, report);
    compare::ablation(suite, report);
    compare::timeline(suite, report);

    std::ostringstream md;
    md << "# shoal compare: the article's Section 4\n\n";
    md << "Every shipped variant of `missions/` (" << result.runs.size() << " runs, " << jobs
       << " in parallel). Each table is also in `tables/`; the figures are in `figures/` and are "
          "drawn by "
          "`scripts/figures.py` from the runs' time series.\n\n";
    if (opt.t_end) {
        md << "**Shortened runs: every run stopped at t = " << num(*opt.t_end, 1)
           << " s, so the numbers below are not comparable with the article's 800 s.**\n\n";
    }
    md << "## Verdicts, claim by claim\n\n";
    std::vector<std::vector<std::string>> claims;
    for (const auto& c : report.claims)
        claims.push_back({c.claim, "**" + c.verdict + "**", c.evidence});
    md << table({"the article claims", "shoal", "evidence"}, claims) << '\n';
    for (const auto& sec : report.sections) {
        const std::string rel = "tables/" + sec.file + ".md";
        write_text(out / rel, "# " + sec.title + "\n\n" + sec.body);
        result.files.push_back(rel);
        md << "## " << sec.title << "\n\n" << sec.body << "\n([" << rel << "](" << rel << "))\n\n";
    }
    md << "## Figures\n\n";
    for (const auto& f : figure_files()) md << "![" << f << "](" << f << ")\n\n";
    md << "## Runs\n\n";
    std::vector<std::vector<std::string>> runs;
    for (const auto& run : result.runs) {
        runs.push_back({"`" + run.id + "`", outcome(run.metrics), num(run.wall_seconds, 2) + " s"});
    }
    md << table({"variant", "outcome", "wall time"}, runs);
    write_text(out / "report.md", md.str());
    result.files.push_back("report.md");
    return result;
}

}  // namespace shoal
