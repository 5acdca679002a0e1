#include "sim/compare.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sim/mission_json.hpp"
#include "sim/run.hpp"

namespace shoal {

namespace fs = std::filesystem;

namespace {

// Runs whose time series the figures read (scripts/figures.py).
const std::set<std::string> kTimeseriesRuns = {"paper",
                                               "paper-topology-b-noise",
                                               "variants/paper-fsmc",
                                               "variants/paper-fxetc-topology-b-noise",
                                               "variants/paper-do",
                                               "variants/paper-eso"};

// The article's Section 4 numbers (Tables 3 and 4, Fig. 14's text).
constexpr long kArticleEvents[5] = {664, 632, 623, 995, 514};
constexpr double kArticleRates[5] = {58.5, 60.5, 60.1, 37.8, 67.9};
constexpr long kArticleTable4Proposed[5] = {661, 648, 645, 929, 518};
constexpr double kArticleTable4ProposedRate[5] = {58.7, 59.5, 59.7, 41.9, 67.6};
constexpr long kArticleTable4Fxetc[5] = {763, 833, 783, 1072, 623};
constexpr double kArticleTable4FxetcRate[5] = {52.3, 47.9, 51.1, 33.0, 61.1};
constexpr const char* kArticleRmseZ[5] = {"0.0847", "0.0886", "0.0905", "smaller", "0.0957"};

std::string num(double x, int precision = 3) {
    if (std::isnan(x)) return "-";
    if (std::isinf(x)) return "never";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", precision, x);
    return buf;
}

std::string seconds(double t) { return std::isinf(t) ? "never" : num(t, 1) + " s"; }
std::string percent(double rate) { return num(100.0 * rate, 1) + " %"; }

std::string table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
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

class Suite {
public:
    explicit Suite(const std::vector<VariantRun>& runs) : runs_(runs) {}
    const RunMetrics* get(const std::string& id) const {
        for (const auto& r : runs_) {
            if (r.id == id) return &r.metrics;
        }
        return nullptr;
    }
    const std::vector<VariantRun>& runs() const { return runs_; }

private:
    const std::vector<VariantRun>& runs_;
};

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

// Each comparison: its table (markdown) and its verdicts on the article's claims.
struct Section {
    std::string file;      // tables/<file>.md
    std::string title;
    std::string body;
};

struct Claim {
    std::string claim;
    std::string verdict;   // "reproduces", "partly", "does not reproduce"
    std::string evidence;
};

struct Report {
    std::vector<Section> sections;
    std::vector<Claim> claims;
};

const std::string kMissing = "(variant not run)";

void table3(const Suite& s, Report& r) {
    const RunMetrics* et = s.get("paper");
    const RunMetrics* tt = s.get("variants/paper-time-triggered");
    if (!et || !tt) return;
    std::vector<std::vector<std::string>> rows;
    for (std::size_t i = 0; i < et->followers.size(); ++i) {
        const auto& f = et->followers[i];
        const bool article = i < 5;
        rows.push_back({f.name, article ? "1600" : "-", article ? std::to_string(kArticleEvents[i]) : "-",
                        article ? num(kArticleRates[i], 1) + " %" : "-", std::to_string(tt->followers[i].events),
                        std::to_string(f.events), percent(f.saving_rate),
                        num(f.min_interval, 2) + " / " + num(f.mean_interval, 2) + " s"});
    }
    r.sections.push_back(
        {"table3_events", "Table 3: controller updates with and without the event trigger",
         "Article (Table 3) beside shoal (`paper` and `variants/paper-time-triggered`, 800 s, T = 0.5 s).\n\n" +
             table({"AUV", "article: without", "article: with", "article: rate", "shoal: without", "shoal: with",
                    "shoal: rate", "shoal: min / mean gap"},
                   rows)});
    const double saving = mean_saving(*et);
    bool time_all = true;
    for (const auto& f : tt->followers) time_all = time_all && f.events == f.samples;
    r.claims.push_back({"Event triggering saves 38-68 % of the controller updates (Table 3)",
                        saving >= 0.378 ? "reproduces" : "does not reproduce",
                        "shoal saves " + percent(saving) + " on average (per follower " +
                            percent(et->followers.front().saving_rate) + " .. " +
                            percent(et->followers.back().saving_rate) +
                            "); the time-triggered run has one event per sample: " + (time_all ? "yes" : "no") +
                            ". Shoal's practical trigger compares interval means (section 9), which is why it saves more."});
    const double gap = min_interval(*et);
    r.claims.push_back({"No Zeno behaviour (Theorem 5)", gap >= et->sampling_period - 1e-9 ? "reproduces" : "does not reproduce",
                        "minimum inter-event time " + num(gap, 2) + " s, the sampling period " +
                            num(et->sampling_period, 2) + " s (trivial on samples)."});
}

void table4(const Suite& s, Report& r) {
    const RunMetrics* pr = s.get("paper-topology-b-noise");
    const RunMetrics* fx = s.get("variants/paper-fxetc-topology-b-noise");
    if (!pr || !fx) return;
    std::vector<std::vector<std::string>> rows;
    for (std::size_t i = 0; i < pr->followers.size() && i < fx->followers.size(); ++i) {
        const auto& a = pr->followers[i];
        const auto& b = fx->followers[i];
        const bool article = i < 5;
        rows.push_back({a.name,
                        article ? std::to_string(kArticleTable4Proposed[i]) + " (" +
                                      num(kArticleTable4ProposedRate[i], 1) + " %)"
                                : "-",
                        article ? std::to_string(kArticleTable4Fxetc[i]) + " (" + num(kArticleTable4FxetcRate[i], 1) +
                                      " %)"
                                : "-",
                        std::to_string(a.events) + " (" + percent(a.saving_rate) + ")", num(a.rmse_e1_z, 4),
                        std::to_string(b.events) + " (" + percent(b.saving_rate) + ")", num(b.rmse_e1_z, 4)});
    }
    std::string body =
        "Topology B with measurement noise of variance 0.002: `paper-topology-b-noise` (proposed) and "
        "`variants/paper-fxetc-topology-b-noise` (FxETC: fixed-time feedback without the integral surface, "
        "static threshold).\n\n" +
        table({"AUV", "article: proposed", "article: FxETC", "shoal: proposed", "RMSE e1_z", "shoal: FxETC",
               "RMSE e1_z"},
              rows) +
        "\n" +
        table({"run", "status", "formation settling", "steady formation error (m)", "steady angle error (rad)"},
              {{"proposed", outcome(*pr), seconds(pr->settling[kFormationPosition]),
                num(pr->steady[kFormationPosition], 4), num(pr->steady[kFormationAngle], 4)},
               {"FxETC", outcome(*fx), seconds(fx->settling[kFormationPosition]),
                num(fx->steady[kFormationPosition], 4), num(fx->steady[kFormationAngle], 4)}});
    r.sections.push_back({"table4_topology_b_noise", "Table 4: proposed vs FxETC on topology B with noise", body});
    const bool both_run = pr->status == RunStatus::finished && fx->status == RunStatus::finished;
    r.claims.push_back(
        {"Under topology B with measurement noise the formation still converges (Section 4)",
         pr->status == RunStatus::finished && pr->steady[kFormationPosition] < 0.1 ? "reproduces" : "does not reproduce",
         "proposed: " + outcome(*pr) + ", formation settles at " + seconds(pr->settling[kFormationPosition]) +
             ", steady error " + num(pr->steady[kFormationPosition], 4) + " m (noise-free A: see Table 3's run)."});
    const double sp = mean_saving(*pr), sf = mean_saving(*fx);
    const bool saves_more = sp > sf;
    const bool more_accurate = pr->steady[kFormationPosition] <= fx->steady[kFormationPosition];
    r.claims.push_back(
        {"The proposed controller saves more than FxETC with satisfactory accuracy (Table 4)",
         !both_run ? "does not reproduce" : (saves_more && more_accurate ? "reproduces" : (saves_more ? "partly" : "does not reproduce")),
         "mean saving " + percent(sp) + " (proposed) vs " + percent(sf) + " (FxETC; article 58.7-67.6 % vs 33-61 %); steady formation error " +
             num(pr->steady[kFormationPosition], 4) + " vs " + num(fx->steady[kFormationPosition], 4) +
             " m. FxETC here is the fixed-time consensus feedback without the integral sliding surface, "
             "triggered on a static threshold (docs/baselines.md)."});
}

void observers(const Suite& s, Report& r) {
    struct Row {
        const char* id;
        const char* label;
    };
    const Row rows_in[] = {{"paper", "FxTDO (k3 = 30, input filter 0.05 s)"},
                           {"variants/paper-do", "DO, 2 rad/s"},
                           {"variants/paper-eso", "ESO, 5 rad/s"},
                           {"sweep/paper-do-bandwidth-5", "DO, 5 rad/s"},
                           {"sweep/paper-do-bandwidth-10", "DO, 10 rad/s"},
                           {"sweep/paper-do-bandwidth-20", "DO, 20 rad/s"},
                           {"sweep/paper-eso-bandwidth-10", "ESO, 10 rad/s"},
                           {"sweep/paper-eso-bandwidth-20", "ESO, 20 rad/s"},
                           {"ablation/paper-k3-13", "FxTDO with the article's k3 = 13"}};
    std::vector<std::vector<std::string>> rows;
    for (const auto& row : rows_in) {
        const RunMetrics* m = s.get(row.id);
        if (!m) continue;
        rows.push_back({row.label, "`" + std::string(row.id) + "`", outcome(*m),
                        m->followers.empty() ? "-" : seconds(m->followers[0].settling[kDisturbance]),
                        seconds(m->settling[kDisturbance]), num(m->bounds.T_d, 1) + " s",
                        num(m->steady[kDisturbance], 4)});
    }
    r.sections.push_back(
        {"observers", "Disturbance observers: FxTDO vs DO vs ESO (Figs. 3-4)",
         "Settling: `|d^ - d|inf <= 0.02` from then on, inside [0, 400) s (article: FxTDO about 13 s, DO and ESO "
         "slower). Steady: mean over the last 100 s, worst follower.\n\n" +
             table({"observer", "variant", "status", "AUV1 settling", "worst settling", "T_d", "steady |d^ - d|inf"},
                   rows)});
    const RunMetrics* fx = s.get("paper");
    const RunMetrics* d = s.get("variants/paper-do");
    const RunMetrics* e = s.get("variants/paper-eso");
    const RunMetrics* d20 = s.get("sweep/paper-do-bandwidth-20");
    if (!fx || !d || !e) return;
    const double t_fx = fx->followers.empty() ? NAN : fx->followers[0].settling[kDisturbance];
    r.claims.push_back({"The FxTDO converges in about 13 s, inside its fixed-time bound T_d of about 30 s (Theorem 1)",
                        t_fx <= fx->bounds.T_d ? "reproduces" : "does not reproduce",
                        "AUV1 settles at " + seconds(t_fx) + " (worst follower " + seconds(fx->settling[kDisturbance]) +
                            ") against T_d = " + num(fx->bounds.T_d, 1) + " s."});
    const bool faster = fx->settling[kDisturbance] < d->settling[kDisturbance] &&
                        fx->settling[kDisturbance] < e->settling[kDisturbance];
    const bool finer = fx->steady[kDisturbance] < d->steady[kDisturbance] && fx->steady[kDisturbance] < e->steady[kDisturbance];
    std::string evidence = "at the default bandwidths (DO 2, ESO 5 rad/s: the smallest that survive the disturbances), FxTDO settles at " +
                           seconds(fx->settling[kDisturbance]) + " vs DO " + seconds(d->settling[kDisturbance]) + ", ESO " +
                           seconds(e->settling[kDisturbance]) + "; steady error " + num(fx->steady[kDisturbance], 4) +
                           " vs " + num(d->steady[kDisturbance], 4) + ", " + num(e->steady[kDisturbance], 4) + ".";
    bool ranking_holds = true;
    if (d20 && d20->status == RunStatus::finished) {
        ranking_holds = d20->steady[kDisturbance] > fx->steady[kDisturbance] &&
                        d20->settling[kDisturbance] > fx->settling[kDisturbance];
        evidence += " A DO at 20 rad/s settles at " + seconds(d20->settling[kDisturbance]) + " with steady error " +
                    num(d20->steady[kDisturbance], 4) + ": " +
                    (ranking_holds ? "the FxTDO still leads." : "the ranking depends on the bandwidth one picks.");
    }
    r.claims.push_back({"The FxTDO converges faster and more precisely than DO and ESO (Figs. 3-4)",
                        faster && finer ? (ranking_holds ? "reproduces" : "partly") : "does not reproduce", evidence});
}

void leader_observer(const Suite& s, Report& r) {
    const RunMetrics* zero = s.get("ablation/paper-initial-zero");
    const RunMetrics* plan = s.get("paper");
    if (!zero || !plan) return;
    std::vector<std::vector<std::string>> rows = {
        {"leader-plan (`paper`)", seconds(plan->settling[kLeaderPosition]), seconds(plan->settling[kLeaderVelocity]),
         num(plan->bounds.T_e, 1) + " s", num(plan->steady[kLeaderPosition], 4)},
        {"zero, the article's (`ablation/paper-initial-zero`)", seconds(zero->settling[kLeaderPosition]),
         seconds(zero->settling[kLeaderVelocity]), num(zero->bounds.T_e, 1) + " s", num(zero->steady[kLeaderPosition], 4)}};
    r.sections.push_back({"leader_observer", "Leader-state observer FxTSO (Figs. 5-6)",
                          "Settling: `|p^ - p0|inf <= 0.1 m`, `|v^ - v0|inf <= 0.02 m/s` (article: about 10 s "
                          "against T_e about 15 s).\n\n" +
                              table({"initial estimate", "position settling", "velocity settling", "T_e",
                                     "steady |p^ - p0|inf (m)"},
                                    rows)});
    const double t = std::max(zero->settling[kLeaderPosition], zero->settling[kLeaderVelocity]);
    r.claims.push_back({"The FxTSO rebuilds the leader's state in about 10 s, inside T_e of about 15 s (Theorem 2)",
                        t <= zero->bounds.T_e ? "reproduces" : "does not reproduce",
                        "from zero estimates (the article's start) both tolerances hold from " + seconds(t) +
                            " against T_e = " + num(zero->bounds.T_e, 1) +
                            " s, with delay prediction on: Theorem 2 ignores the delays, and the observers' "
                            "consensus over 2-3 s old neighbour estimates rings down slowly even for the followers "
                            "that hear the leader directly. Started at the leader's plan (`paper`) the estimates "
                            "hold the tolerance from t = " + seconds(std::max(plan->settling[kLeaderPosition],
                                                                               plan->settling[kLeaderVelocity])) +
                            "."});
}

void formation(const Suite& s, Report& r) {
    const RunMetrics* p = s.get("paper");
    const RunMetrics* f = s.get("variants/paper-fsmc");
    if (!p || !f) return;
    auto row = [](const char* name, const RunMetrics& m) {
        return std::vector<std::string>{name,
                                        outcome(m),
                                        seconds(m.settling[kFormationPosition]),
                                        seconds(m.settling[kFormationAngle]),
                                        num(m.bounds.T_s, 1) + " s",
                                        num(m.steady[kFormationPosition], 4),
                                        num(m.steady[kFormationAngle], 5),
                                        percent(mean_saving(m))};
    };
    r.sections.push_back(
        {"formation_settling", "Formation settling: proposed vs FSMC (Figs. 7-11)",
         "Settling: `|p_i - o_i - p0|xyz,inf <= 0.2 m` and `|p_i - p0|theta,psi,inf <= 0.02 rad` (article: about 60 s "
         "against T_s about 102 s).\n\n" +
             table({"controller", "status", "position settling", "angle settling", "T_s (shoal)", "steady position (m)",
                    "steady angle (rad)", "mean saving"},
                   {row("proposed (`paper`)", *p), row("FSMC (`variants/paper-fsmc`)", *f)})});
    const double tp = std::max(p->settling[kFormationPosition], p->settling[kFormationAngle]);
    const double tf = std::max(f->settling[kFormationPosition], f->settling[kFormationAngle]);
    r.claims.push_back({"The formation converges in about 60 s, inside T_s of about 102 s (Theorem 3)",
                        tp <= 102.0 ? "reproduces" : "does not reproduce",
                        "shoal's formation settles at " + seconds(tp) + ". Its own T_s is " + num(p->bounds.T_s, 1) +
                            " s, not 102 s: Theorem 3's last two terms are 150.7 / lambda_min s and lambda_min(sym(L+R)) = " +
                            num(p->bounds.lambda_min, 3) + " on topology A (docs/modelling.md)."});
    r.claims.push_back({"The proposed controller converges faster than the finite-time SMC (Figs. 8-11)",
                        tp < tf - 0.5 ? "reproduces" : "does not reproduce",
                        "proposed " + seconds(tp) + " vs FSMC " + seconds(tf) +
                            " (FSMC = the same law without its super-linear terms; with the section 9 power cap at 0.1 "
                            "those terms are nearly linear, so the two laws differ little in the transient)."});
}

void tradeoff(const Suite& s, Report& r) {
    const RunMetrics* p = s.get("paper");
    if (!p) return;
    std::vector<std::vector<std::string>> per_follower;
    for (std::size_t i = 0; i < p->followers.size(); ++i) {
        const auto& f = p->followers[i];
        per_follower.push_back({f.name, i < 5 ? num(kArticleRates[i], 1) + " %" : "-", i < 5 ? kArticleRmseZ[i] : "-",
                                std::to_string(f.events), percent(f.saving_rate), num(f.rmse_e1_z, 4)});
    }
    struct Point {
        double events, rmse;
    };
    std::vector<Point> points;
    std::vector<std::vector<std::string>> sweep;
    const std::pair<const char*, const char*> ids[] = {{"sweep/paper-kappa5-0.05", "0.05"},
                                                       {"sweep/paper-kappa5-0.1", "0.1"},
                                                       {"paper", "0.2 (paper)"},
                                                       {"sweep/paper-kappa5-0.4", "0.4"},
                                                       {"sweep/paper-kappa5-0.8", "0.8"},
                                                       {"variants/paper-time-triggered", "time-triggered"}};
    for (const auto& [id, label] : ids) {
        const RunMetrics* m = s.get(id);
        if (!m || m->status != RunStatus::finished) continue;
        sweep.push_back({label, "`" + std::string(id) + "`", num(mean_events(*m), 0), percent(mean_saving(*m)),
                         num(mean_rmse_z(*m), 4), num(m->steady[kFormationPosition], 4)});
        for (const auto& f : m->followers) points.push_back({double(f.events), f.rmse_e1_z});
    }
    double correlation = NAN;
    if (points.size() >= 3) {
        double me = 0, mr = 0;
        for (const auto& q : points) {
            me += q.events;
            mr += q.rmse;
        }
        me /= double(points.size());
        mr /= double(points.size());
        double cov = 0, ve = 0, vr = 0;
        for (const auto& q : points) {
            cov += (q.events - me) * (q.rmse - mr);
            ve += (q.events - me) * (q.events - me);
            vr += (q.rmse - mr) * (q.rmse - mr);
        }
        correlation = cov / std::sqrt(ve * vr);
    }
    r.sections.push_back(
        {"tradeoff", "Figure 14: z-axis RMSE of e1 against the event count",
         "Per follower on the paper mission, beside the article's Fig. 14 text:\n\n" +
             table({"AUV", "article: rate", "article: RMSE z", "shoal: events", "shoal: rate", "shoal: RMSE e1_z"},
                   per_follower) +
             "\nThe trigger's constant threshold kappa5 swept (mean over the followers):\n\n" +
             table({"kappa5", "variant", "events", "saving", "RMSE e1_z", "steady formation error (m)"}, sweep) +
             "\nPearson correlation of events and RMSE e1_z over every (run, follower) point: " + num(correlation, 3) +
             ".\n"});
    r.claims.push_back({"More events give lower RMSE: an inverse correlation (Fig. 14)",
                        correlation < -0.3 ? "reproduces" : "does not reproduce",
                        "correlation " + num(correlation, 3) + " over " + std::to_string(points.size()) +
                            " points (kappa5 from 0.05 to 0.8 and time-triggered). Under `trigger.holds = broadcast` "
                            "the command is recomputed every step and the trigger only gates message 3, so the event "
                            "count barely moves the tracking error; the RMSE over 800 s is set by the initial "
                            "transient. Shoal's RMSE e1_z is " +
                            num(mean_rmse_z(*p), 4) + " on average (article 0.085-0.096)."});
}

void compensation(const Suite& s, Report& r) {
    const RunMetrics* pr = s.get("paper");
    const RunMetrics* no = s.get("variants/paper-no-predict");
    if (!pr || !no) return;
    auto row = [](const char* name, const RunMetrics& m) {
        return std::vector<std::string>{name, outcome(m), num(m.steady[kLeaderPosition], 4),
                                        num(m.steady[kLeaderVelocity], 5), num(m.steady[kFormationPosition], 4),
                                        seconds(m.settling[kFormationPosition])};
    };
    r.sections.push_back(
        {"compensation", "Delay compensation: none vs predict",
         "Steady-state errors (mean over the last 100 s, worst follower).\n\n" +
             table({"compensation", "status", "steady |p^ - p0|inf (m)", "steady |v^ - v0|inf (m/s)",
                    "steady formation error (m)", "formation settling"},
                   {row("predict (`paper`)", *pr), row("none, the article's (`variants/paper-no-predict`)", *no)})});
    r.claims.push_back({"The FxTSO compensates the communication delays (Section 3.2, Figs. 5-6)",
                        no->steady[kLeaderPosition] <= 0.1 ? "reproduces" : "does not reproduce",
                        "as written (no prediction) the FxTSO carries a steady bias of " +
                            num(no->steady[kLeaderPosition], 3) + " m (about |v0| x delay per link), and the formation inherits " +
                            num(no->steady[kFormationPosition], 3) + " m; with the known leader model (`predict`) the bias is " +
                            num(pr->steady[kLeaderPosition], 4) + " m."});
}

void ablation(const Suite& s, Report& r) {
    struct Row {
        const char* id;
        const char* base;
        const char* sw;
    };
    const Row rows_in[] = {
        {"ablation/paper-holds-control", "paper", "trigger.holds = control"},
        {"ablation/paper-coupling-paper", "paper", "controller.coupling = paper"},
        {"ablation/paper-compensation-none", "paper", "channel.compensation = none"},
        {"ablation/paper-no-power-cap", "paper", "controller.power_cap = none"},
        {"ablation/paper-initial-zero", "paper", "observers.initial_estimate = zero"},
        {"ablation/paper-k3-13", "paper", "fxtdo.k3 = 13"},
        {"ablation/paper-gamma-1", "paper", "consensus.neighbour_weight = 1"},
        {"ablation/paper-no-input-filter", "paper", "fxtdo.input_filter_tau = 0"},
        {"ablation/paper-no-average", "paper", "sampling.average = off"},
        {"ablation/b-noise-gamma-1", "paper-topology-b-noise", "consensus.neighbour_weight = 1 (B, noise)"},
        {"ablation/b-noise-no-input-filter", "paper-topology-b-noise", "fxtdo.input_filter_tau = 0 (B, noise)"},
        {"ablation/b-noise-no-average", "paper-topology-b-noise", "sampling.average = off (B, noise)"},
    };
    std::vector<std::vector<std::string>> rows;
    for (const auto& row : rows_in) {
        const RunMetrics* m = s.get(row.id);
        const RunMetrics* b = s.get(row.base);
        if (!m || !b) continue;
        std::string effect;
        if (m->status == RunStatus::diverged) {
            effect = "diverges: " + m->divergence;
        } else {
            std::vector<std::string> parts;
            auto ratio = [&](int q, const char* what) {
                const double x = m->steady[q], y = b->steady[q];
                if (x > 2.0 * y && x - y > 1e-3) parts.push_back(what + std::string(" ") + num(x / y, 1) + "x worse");
            };
            ratio(kFormationPosition, "steady formation error");
            ratio(kDisturbance, "steady disturbance estimate");
            ratio(kLeaderPosition, "steady FxTSO bias");
            if (mean_saving(*m) < mean_saving(*b) - 0.1) {
                parts.push_back("saving falls to " + percent(mean_saving(*m)));
            }
            if (m->settling[kFormationPosition] > b->settling[kFormationPosition] + 5.0) {
                parts.push_back("formation settles later (" + seconds(m->settling[kFormationPosition]) + ")");
            }
            if (parts.empty()) effect = "no measurable harm in this scenario";
            for (std::size_t k = 0; k < parts.size(); ++k) effect += (k ? "; " : "") + parts[k];
        }
        rows.push_back({row.sw, "`" + std::string(row.id) + "`", m->status == RunStatus::diverged ? "diverged" : "finished",
                        seconds(m->settling[kFormationPosition]), num(m->steady[kFormationPosition], 4),
                        num(m->steady[kDisturbance], 4), num(m->steady[kLeaderPosition], 4), percent(mean_saving(*m)),
                        effect});
    }
    r.sections.push_back(
        {"ablation", "Ablation: each practical switch of SCENARIO.md section 9 turned back, one at a time",
         "Base runs: `paper` (topology A, no noise) and `paper-topology-b-noise`. Steady values are means over the "
         "last 100 s (worst follower); `-` where the run diverged.\n\n" +
             table({"switch turned back", "variant", "status", "formation settling", "steady formation (m)",
                    "steady |d^ - d| ", "steady FxTSO bias (m)", "saving", "what happens"},
                   rows)});
}

void literal(const Suite& s, Report& r) {
    const RunMetrics* l = s.get("paper-literal");
    if (!l) return;
    r.sections.push_back(
        {"literal", "The article's scheme exactly as written",
         "`paper-literal` (SCENARIO.md sections 1-8): " + outcome(*l) +
             ".\n\nWhy, per SCENARIO.md section 9, each enough on its own (the ablation rows show each one):\n\n"
             "1. the Table 2 start puts the followers 25-110 m from their slots, and `b4 sig^(7/3)(e1)` asks for "
             "about 10^4 m/s^2 (`ablation/paper-no-power-cap`);\n"
             "2. holding U for 0.5 s between events turns the fractional powers' infinite gain at zero into a "
             "growing oscillation (`ablation/paper-holds-control`);\n"
             "3. mixing 2-3 s old g_j through the dense (L+R)^-1 is unstable even with updates every step "
             "(`ablation/paper-coupling-paper`).\n"});
    r.claims.push_back({"The scheme as printed (eq. 30 with a zero-order hold, (L+R)^-1 coupling, no prediction) "
                        "drives the formation",
                        l->status == RunStatus::finished ? "reproduces" : "does not reproduce",
                        l->status == RunStatus::diverged
                            ? l->divergence + ". Sampled at T = 0.5 s the fractional powers, the super-linear initial "
                                              "commands and the delayed dense coupling each destabilise it (SCENARIO.md "
                                              "section 9); the ablation table shows which switch does what."
                            : "it finished."});
}

void write_text(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream out(path);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

std::vector<VariantRun> find_variants(const std::string& missions_dir) {
    std::vector<VariantRun> runs;
    const fs::path root(missions_dir);
    if (!fs::is_directory(root)) throw std::runtime_error("no missions folder at " + missions_dir);
    auto add_folder = [&](const fs::path& folder) {
        if (!fs::is_directory(folder)) return;
        for (const auto& entry : fs::directory_iterator(folder)) {
            if (entry.path().extension() != ".json") continue;
            std::string id = fs::relative(entry.path(), root).replace_extension().generic_string();
            runs.push_back({id, entry.path().string(), kTimeseriesRuns.count(id) > 0, {}, 0});
        }
    };
    add_folder(root);
    for (const char* sub : {"variants", "ablation", "sweep"}) add_folder(root / sub);
    std::sort(runs.begin(), runs.end(), [](const VariantRun& a, const VariantRun& b) { return a.id < b.id; });
    return runs;
}

const std::vector<std::string>& figure_files() {
    static const std::vector<std::string> files = {
        "figures/fig02_topology_a.png",            "figures/fig15_topology_b.png",
        "figures/fig03_disturbance_estimates.png", "figures/fig04_estimation_errors.png",
        "figures/fig05_leader_position_estimate.png", "figures/fig06_leader_velocity_estimate.png",
        "figures/fig07_trajectories.png",          "figures/fig08_position_errors.png",
        "figures/fig09_angle_errors.png",          "figures/fig10_velocity_errors.png",
        "figures/fig11_angular_velocity_errors.png", "figures/fig12_control_inputs.png",
        "figures/fig13_inter_event_intervals.png", "figures/fig14_tradeoff.png",
        "figures/fig16_position_errors_b_noise.png", "figures/fig17_angle_errors_b_noise.png",
        "figures/fig18_velocity_errors_b_noise.png", "figures/fig19_angular_velocity_errors_b_noise.png"};
    return files;
}

CompareResult run_compare(const CompareOptions& opt) {
    CompareResult result;
    result.runs = find_variants(opt.missions_dir);
    std::vector<Mission> missions;
    for (const auto& run : result.runs) missions.push_back(load_mission_file(run.file));   // refuse before running

    const fs::path out(opt.out_dir);
    fs::create_directories(out);
    const int jobs = opt.jobs > 0 ? opt.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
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
                    csv.open(dir / "timeseries.csv");
                    ro.timeseries = &csv;
                }
                const auto start = std::chrono::steady_clock::now();
                const RunResult rr = run_mission(missions[k], ro);
                run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                run.metrics = rr.metrics;
                write_text(dir / "metrics.json", metrics_to_json(rr.metrics).dump(2) + "\n");
                if (csv.is_open() && !csv) throw std::runtime_error("cannot write " + (dir / "timeseries.csv").string());
                const std::lock_guard<std::mutex> lock(log_mutex);
                ++done;
                if (opt.log) {
                    char line[512];
                    std::snprintf(line, sizeof line, "[%2zu/%zu] %-40s %-9s %.2f s", done, result.runs.size(),
                                  run.id.c_str(), status_name(run.metrics.status).c_str(), run.wall_seconds);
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

    const Suite suite(result.runs);
    Report report;
    literal(suite, report);
    table3(suite, report);
    table4(suite, report);
    observers(suite, report);
    leader_observer(suite, report);
    formation(suite, report);
    tradeoff(suite, report);
    compensation(suite, report);
    ablation(suite, report);

    std::ostringstream md;
    md << "# shoal compare: the article's Section 4\n\n";
    md << "Every shipped variant of `missions/` (" << result.runs.size() << " runs, " << jobs
       << " in parallel). Each table is also in `tables/`; the figures are in `figures/` and are drawn by "
          "`scripts/figures.py` from the runs' time series.\n\n";
    if (opt.t_end) {
        md << "**Shortened runs: every run stopped at t = " << num(*opt.t_end, 1)
           << " s, so the numbers below are not comparable with the article's 800 s.**\n\n";
    }
    md << "## Verdicts, claim by claim\n\n";
    std::vector<std::vector<std::string>> claims;
    for (const auto& c : report.claims) claims.push_back({c.claim, "**" + c.verdict + "**", c.evidence});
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
