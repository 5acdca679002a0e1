// The comparisons that put the article's printed numbers beside shoal's: Table 3 (events),
// Table 4 (topology B with noise), Fig. 14 (the trade-off) and the scheme as printed.
#include <cmath>
#include <limits>

#include "study/compare_report.hpp"

namespace shoal::compare {

namespace {

// The article's Section 4 numbers (Tables 3 and 4, Fig. 14's text).
constexpr long kArticleEvents[5] = {664, 632, 623, 995, 514};
constexpr double kArticleRates[5] = {58.5, 60.5, 60.1, 37.8, 67.9};
constexpr long kArticleTable4Proposed[5] = {661, 648, 645, 929, 518};
constexpr double kArticleTable4ProposedRate[5] = {58.7, 59.5, 59.7, 41.9, 67.6};
constexpr long kArticleTable4Fxetc[5] = {763, 833, 783, 1072, 623};
constexpr double kArticleTable4FxetcRate[5] = {52.3, 47.9, 51.1, 33.0, 61.1};
constexpr const char* kArticleRmseZ[5] = {"0.0847", "0.0886", "0.0905", "smaller", "0.0957"};

}  // namespace

void table3(const Suite& s, Report& r) {
    const RunMetrics* et = s.get("paper");
    const RunMetrics* tt = s.get("variants/paper-time-triggered");
    if (!et || !tt) return;
    std::vector<std::vector<std::string>> rows;
    for (std::size_t i = 0; i < et->followers.size(); ++i) {
        const auto& f = et->followers[i];
        const bool article = i < 5;
        rows.push_back({f.name, article ? "1600" : "-",
                        article ? std::to_string(kArticleEvents[i]) : "-",
                        article ? num(kArticleRates[i], 1) + " %" : "-",
                        std::to_string(tt->followers[i].events), std::to_string(f.events),
                        percent(f.saving_rate),
                        num(f.min_interval, 2) + " / " + num(f.mean_interval, 2) + " s"});
    }
    r.sections.push_back(
        {"table3_events", "Table 3: controller updates with and without the event trigger",
         "Article (Table 3) beside shoal (`paper` and `variants/paper-time-triggered`, 800 s, T = "
         "0.5 s).\n\n" +
             table({"AUV", "article: without", "article: with", "article: rate", "shoal: without",
                    "shoal: with", "shoal: rate", "shoal: min / mean gap"},
                   rows)});
    const double saving = mean_saving(*et);
    bool time_all = true;
    for (const auto& f : tt->followers) time_all = time_all && f.events == f.samples;
    r.claims.push_back(
        {"Event triggering saves 38-68 % of the controller updates (Table 3)",
         saving >= 0.378 ? "reproduces" : "does not reproduce",
         "shoal saves " + percent(saving) + " on average (per follower " +
             percent(et->followers.front().saving_rate) + " .. " +
             percent(et->followers.back().saving_rate) +
             "); the time-triggered run has one event per sample: " + (time_all ? "yes" : "no") +
             ". Shoal's practical trigger compares interval means (section 9), which is why it "
             "saves more."});
    const double gap = min_interval(*et);
    r.claims.push_back({"No Zeno behaviour (Theorem 5)",
                        gap >= et->sampling_period - 1e-9 ? "reproduces" : "does not reproduce",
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
        rows.push_back(
            {a.name,
             article ? std::to_string(kArticleTable4Proposed[i]) + " (" +
                           num(kArticleTable4ProposedRate[i], 1) + " %)"
                     : "-",
             article ? std::to_string(kArticleTable4Fxetc[i]) + " (" +
                           num(kArticleTable4FxetcRate[i], 1) + " %)"
                     : "-",
             std::to_string(a.events) + " (" + percent(a.saving_rate) + ")", num(a.rmse_e1_z, 4),
             std::to_string(b.events) + " (" + percent(b.saving_rate) + ")", num(b.rmse_e1_z, 4)});
    }
    std::string body =
        "Topology B with measurement noise of variance 0.002: `paper-topology-b-noise` (proposed) "
        "and "
        "`variants/paper-fxetc-topology-b-noise` (FxETC: fixed-time feedback without the integral "
        "surface, "
        "static threshold).\n\n" +
        table({"AUV", "article: proposed", "article: FxETC", "shoal: proposed", "RMSE e1_z",
               "shoal: FxETC", "RMSE e1_z"},
              rows) +
        "\n" +
        table({"run", "status", "formation settling", "steady formation error (m)",
               "steady angle error (rad)"},
              {{"proposed", outcome(*pr), seconds(pr->settling[kFormationPosition]),
                num(pr->steady[kFormationPosition], 4), num(pr->steady[kFormationAngle], 4)},
               {"FxETC", outcome(*fx), seconds(fx->settling[kFormationPosition]),
                num(fx->steady[kFormationPosition], 4), num(fx->steady[kFormationAngle], 4)}});
    r.sections.push_back(
        {"table4_topology_b_noise", "Table 4: proposed vs FxETC on topology B with noise", body});
    const bool both_run = pr->status == RunStatus::finished && fx->status == RunStatus::finished;
    r.claims.push_back(
        {"Under topology B with measurement noise the formation still converges (Section 4)",
         pr->status == RunStatus::finished && pr->steady[kFormationPosition] < 0.1
             ? "reproduces"
             : "does not reproduce",
         "proposed: " + outcome(*pr) + ", formation settles at " +
             seconds(pr->settling[kFormationPosition]) + ", steady error " +
             num(pr->steady[kFormationPosition], 4) + " m (noise-free A: see Table 3's run)."});
    const double sp = mean_saving(*pr), sf = mean_saving(*fx);
    const bool saves_more = sp > sf;
    const bool more_accurate = pr->steady[kFormationPosition] <= fx->steady[kFormationPosition];
    r.claims.push_back(
        {"The proposed controller saves more than FxETC with satisfactory accuracy (Table 4)",
         !both_run ? "does not reproduce"
                   : (saves_more && more_accurate ? "reproduces"
                                                  : (saves_more ? "partly" : "does not reproduce")),
         "mean saving " + percent(sp) + " (proposed) vs " + percent(sf) +
             " (FxETC; article 58.7-67.6 % vs 33-61 %); steady formation error " +
             num(pr->steady[kFormationPosition], 4) + " vs " +
             num(fx->steady[kFormationPosition], 4) +
             " m. FxETC here is the fixed-time consensus feedback without the integral sliding "
             "surface, "
             "triggered on a static threshold (docs/baselines.md)."});
}

void tradeoff(const Suite& s, Report& r) {
    const RunMetrics* p = s.get("paper");
    if (!p) return;
    std::vector<std::vector<std::string>> per_follower;
    for (std::size_t i = 0; i < p->followers.size(); ++i) {
        const auto& f = p->followers[i];
        per_follower.push_back({f.name, i < 5 ? num(kArticleRates[i], 1) + " %" : "-",
                                i < 5 ? kArticleRmseZ[i] : "-", std::to_string(f.events),
                                percent(f.saving_rate), num(f.rmse_e1_z, 4)});
    }
    struct Point {
        double events, rmse;
    };
    std::vector<Point> points;
    std::vector<std::vector<std::string>> sweep;
    const std::pair<const char*, const char*> ids[] = {
        {"sweep/paper-kappa5-0.05", "0.05"},
        {"sweep/paper-kappa5-0.1", "0.1"},
        {"paper", "0.2 (paper)"},
        {"sweep/paper-kappa5-0.4", "0.4"},
        {"sweep/paper-kappa5-0.8", "0.8"},
        {"variants/paper-time-triggered", "time-triggered"}};
    for (const auto& [id, label] : ids) {
        const RunMetrics* m = s.get(id);
        if (!m || m->status != RunStatus::finished) continue;
        sweep.push_back({label, "`" + std::string(id) + "`", num(mean_events(*m), 0),
                         percent(mean_saving(*m)), num(mean_rmse_z(*m), 4),
                         num(m->steady[kFormationPosition], 4)});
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
             table({"AUV", "article: rate", "article: RMSE z", "shoal: events", "shoal: rate",
                    "shoal: RMSE e1_z"},
                   per_follower) +
             "\nThe trigger's constant threshold kappa5 swept (mean over the followers):\n\n" +
             table({"kappa5", "variant", "events", "saving", "RMSE e1_z",
                    "steady formation error (m)"},
                   sweep) +
             "\nPearson correlation of events and RMSE e1_z over every (run, follower) point: " +
             num(correlation, 3) + ".\n"});
    r.claims.push_back(
        {"More events give lower RMSE: an inverse correlation (Fig. 14)",
         correlation < -0.3 ? "reproduces" : "does not reproduce",
         "correlation " + num(correlation, 3) + " over " + std::to_string(points.size()) +
             " points (kappa5 from 0.05 to 0.8 and time-triggered). Under `trigger.holds = "
             "broadcast` "
             "the command is recomputed every step and the trigger only gates message 3, so the "
             "event "
             "count barely moves the tracking error; the RMSE over 800 s is set by the initial "
             "transient. Shoal's RMSE e1_z is " +
             num(mean_rmse_z(*p), 4) + " on average (article 0.085-0.096)."});
}

void literal(const Suite& s, Report& r) {
    const RunMetrics* l = s.get("paper-literal");
    if (!l) return;
    r.sections.push_back(
        {"literal", "The article's scheme exactly as written",
         "`paper-literal` (docs/scenario.md sections 1-8): " + outcome(*l) +
             ".\n\nWhy, per docs/scenario.md section 9, each enough on its own (the "
             "ablation rows show each one):\n\n"
             "1. the Table 2 start puts the followers 25-110 m from their slots, "
             "and `b4 sig^(7/3)(e1)` asks for "
             "about 10^4 m/s^2 (`ablation/paper-no-power-cap`);\n"
             "2. holding U for 0.5 s between events turns the fractional powers' "
             "infinite gain at zero into a "
             "growing oscillation (`ablation/paper-holds-control`);\n"
             "3. mixing 2-3 s old g_j through the dense (L+R)^-1 is unstable even "
             "with updates every step "
             "(`ablation/paper-coupling-paper`).\n"});
    r.claims.push_back(
        {"The scheme as printed (eq. 30 with a zero-order hold, (L+R)^-1 coupling, no prediction) "
         "drives the formation",
         l->status == RunStatus::finished ? "reproduces" : "does not reproduce",
         l->status == RunStatus::diverged
             ? l->divergence +
                   ". Sampled at T = 0.5 s the fractional powers, the super-linear initial "
                   "commands and the delayed dense coupling each destabilise it (docs/scenario.md "
                   "section 9); the ablation table shows which switch does what."
             : "it finished."});
}

}  // namespace shoal::compare
