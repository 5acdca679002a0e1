// The comparisons among shoal's own variants: disturbance and leader observers, formation
// settling against FSMC, delay compensation, and the ablation of docs/scenario.md section 9.
#include <algorithm>
#include <cmath>

#include "study/compare_report.hpp"

namespace shoal::compare {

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
        rows.push_back(
            {row.label, "`" + std::string(row.id) + "`", outcome(*m),
             m->followers.empty() ? "-" : seconds(m->followers[0].settling[kDisturbance]),
             seconds(m->settling[kDisturbance]), num(m->bounds.T_d, 1) + " s",
             num(m->steady[kDisturbance], 4)});
    }
    r.sections.push_back({"observers", "Disturbance observers: FxTDO vs DO vs ESO (Figs. 3-4)",
                          "Settling: `|d^ - d|inf <= 0.02` from then on, inside [0, 400) s "
                          "(article: FxTDO about 13 s, DO and ESO "
                          "slower). Steady: mean over the last 100 s, worst follower.\n\n" +
                              table({"observer", "variant", "status", "AUV1 settling",
                                     "worst settling", "T_d", "steady |d^ - d|inf"},
                                    rows)});
    const RunMetrics* fx = s.get("paper");
    const RunMetrics* d = s.get("variants/paper-do");
    const RunMetrics* e = s.get("variants/paper-eso");
    const RunMetrics* d20 = s.get("sweep/paper-do-bandwidth-20");
    if (!fx || !d || !e) return;
    const double t_fx = fx->followers.empty() ? NAN : fx->followers[0].settling[kDisturbance];
    r.claims.push_back(
        {"The FxTDO converges in about 13 s, inside its fixed-time bound T_d of about 30 s "
         "(Theorem 1)",
         t_fx <= fx->bounds.T_d ? "reproduces" : "does not reproduce",
         "AUV1 settles at " + seconds(t_fx) + " (worst follower " +
             seconds(fx->settling[kDisturbance]) + ") against T_d = " + num(fx->bounds.T_d, 1) +
             " s."});
    const bool faster = fx->settling[kDisturbance] < d->settling[kDisturbance] &&
                        fx->settling[kDisturbance] < e->settling[kDisturbance];
    const bool finer = fx->steady[kDisturbance] < d->steady[kDisturbance] &&
                       fx->steady[kDisturbance] < e->steady[kDisturbance];
    std::string evidence =
        "at the default bandwidths (DO 2, ESO 5 rad/s: the smallest that survive the "
        "disturbances), FxTDO settles at " +
        seconds(fx->settling[kDisturbance]) + " vs DO " + seconds(d->settling[kDisturbance]) +
        ", ESO " + seconds(e->settling[kDisturbance]) + "; steady error " +
        num(fx->steady[kDisturbance], 4) + " vs " + num(d->steady[kDisturbance], 4) + ", " +
        num(e->steady[kDisturbance], 4) + ".";
    bool ranking_holds = true;
    if (d20 && d20->status == RunStatus::finished) {
        ranking_holds = d20->steady[kDisturbance] > fx->steady[kDisturbance] &&
                        d20->settling[kDisturbance] > fx->settling[kDisturbance];
        evidence += " A DO at 20 rad/s settles at " + seconds(d20->settling[kDisturbance]) +
                    " with steady error " + num(d20->steady[kDisturbance], 4) + ": " +
                    (ranking_holds ? "the FxTDO still leads."
                                   : "the ranking depends on the bandwidth one picks.");
    }
    r.claims.push_back(
        {"The FxTDO converges faster and more precisely than DO and ESO (Figs. 3-4)",
         faster && finer ? (ranking_holds ? "reproduces" : "partly") : "does not reproduce",
         evidence});
}

void leader_observer(const Suite& s, Report& r) {
    const RunMetrics* zero = s.get("ablation/paper-initial-zero");
    const RunMetrics* plan = s.get("paper");
    if (!zero || !plan) return;
    std::vector<std::vector<std::string>> rows = {
        {"leader-plan (`paper`)", seconds(plan->settling[kLeaderPosition]),
         seconds(plan->settling[kLeaderVelocity]), num(plan->bounds.T_e, 1) + " s",
         num(plan->steady[kLeaderPosition], 4)},
        {"zero, the article's (`ablation/paper-initial-zero`)",
         seconds(zero->settling[kLeaderPosition]), seconds(zero->settling[kLeaderVelocity]),
         num(zero->bounds.T_e, 1) + " s", num(zero->steady[kLeaderPosition], 4)}};
    r.sections.push_back(
        {"leader_observer", "Leader-state observer FxTSO (Figs. 5-6)",
         "Settling: `|p^ - p0|inf <= 0.1 m`, `|v^ - v0|inf <= 0.02 m/s` (article: about 10 s "
         "against T_e about 15 s).\n\n" +
             table({"initial estimate", "position settling", "velocity settling", "T_e",
                    "steady |p^ - p0|inf (m)"},
                   rows)});
    const double t = std::max(zero->settling[kLeaderPosition], zero->settling[kLeaderVelocity]);
    r.claims.push_back(
        {"The FxTSO rebuilds the leader's state in about 10 s, inside T_e of about 15 s (Theorem "
         "2)",
         t <= zero->bounds.T_e ? "reproduces" : "does not reproduce",
         "from zero estimates (the article's start) both tolerances hold from " + seconds(t) +
             " against T_e = " + num(zero->bounds.T_e, 1) +
             " s, with delay prediction on: Theorem 2 ignores the delays, and the observers' "
             "consensus over 2-3 s old neighbour estimates rings down slowly even for the "
             "followers "
             "that hear the leader directly. Started at the leader's plan (`paper`) the estimates "
             "hold the tolerance from t = " +
             seconds(std::max(plan->settling[kLeaderPosition], plan->settling[kLeaderVelocity])) +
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
         "Settling: `|p_i - o_i - p0|xyz,inf <= 0.2 m` and `|p_i - p0|theta,psi,inf <= 0.02 rad` "
         "(article: about 60 s "
         "against T_s about 102 s).\n\n" +
             table({"controller", "status", "position settling", "angle settling", "T_s (shoal)",
                    "steady position (m)", "steady angle (rad)", "mean saving"},
                   {row("proposed (`paper`)", *p), row("FSMC (`variants/paper-fsmc`)", *f)})});
    const double tp = std::max(p->settling[kFormationPosition], p->settling[kFormationAngle]);
    const double tf = std::max(f->settling[kFormationPosition], f->settling[kFormationAngle]);
    r.claims.push_back(
        {"The formation converges in about 60 s, inside T_s of about 102 s (Theorem 3)",
         tp <= 102.0 ? "reproduces" : "does not reproduce",
         "shoal's formation settles at " + seconds(tp) + ". Its own T_s is " +
             num(p->bounds.T_s, 1) +
             " s, not 102 s: Theorem 3's last two terms are 150.7 / lambda_min s and "
             "lambda_min(sym(L+R)) = " +
             num(p->bounds.lambda_min, 3) + " on topology A (docs/modelling.md)."});
    r.claims.push_back(
        {"The proposed controller converges faster than the finite-time SMC (Figs. 8-11)",
         tp < tf - 0.5 ? "reproduces" : "does not reproduce",
         "proposed " + seconds(tp) + " vs FSMC " + seconds(tf) +
             " (FSMC = the same law without its super-linear terms; with the section 9 power cap "
             "at 0.1 "
             "those terms are nearly linear, so the two laws differ little in the transient)."});
}

void compensation(const Suite& s, Report& r) {
    const RunMetrics* pr = s.get("paper");
    const RunMetrics* no = s.get("variants/paper-no-predict");
    if (!pr || !no) return;
    auto row = [](const char* name, const RunMetrics& m) {
        return std::vector<std::string>{name,
                                        outcome(m),
                                        num(m.steady[kLeaderPosition], 4),
                                        num(m.steady[kLeaderVelocity], 5),
                                        num(m.steady[kFormationPosition], 4),
                                        seconds(m.settling[kFormationPosition])};
    };
    r.sections.push_back(
        {"compensation", "Delay compensation: none vs predict",
         "Steady-state errors (mean over the last 100 s, worst follower).\n\n" +
             table(
                 {"compensation", "status", "steady |p^ - p0|inf (m)", "steady |v^ - v0|inf (m/s)",
                  "steady formation error (m)", "formation settling"},
                 {row("predict (`paper`)", *pr),
                  row("none, the article's (`variants/paper-no-predict`)", *no)})});
    r.claims.push_back({"The FxTSO compensates the communication delays (Section 3.2, Figs. 5-6)",
                        no->steady[kLeaderPosition] <= 0.1 ? "reproduces" : "does not reproduce",
                        "as written (no prediction) the FxTSO carries a steady bias of " +
                            num(no->steady[kLeaderPosition], 3) +
                            " m (about |v0| x delay per link), and the formation inherits " +
                            num(no->steady[kFormationPosition], 3) +
                            " m; with the known leader model (`predict`) the bias is " +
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
        {"ablation/b-noise-gamma-1", "paper-topology-b-noise",
         "consensus.neighbour_weight = 1 (B, noise)"},
        {"ablation/b-noise-no-input-filter", "paper-topology-b-noise",
         "fxtdo.input_filter_tau = 0 (B, noise)"},
        {"ablation/b-noise-no-average", "paper-topology-b-noise",
         "sampling.average = off (B, noise)"},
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
                if (x > 2.0 * y && x - y > 1e-3)
                    parts.push_back(what + std::string(" ") + num(x / y, 1) + "x worse");
            };
            ratio(kFormationPosition, "steady formation error");
            ratio(kDisturbance, "steady disturbance estimate");
            ratio(kLeaderPosition, "steady FxTSO bias");
            if (mean_saving(*m) < mean_saving(*b) - 0.1) {
                parts.push_back("saving falls to " + percent(mean_saving(*m)));
            }
            if (m->settling[kFormationPosition] > b->settling[kFormationPosition] + 5.0) {
                parts.push_back("formation settles later (" +
                                seconds(m->settling[kFormationPosition]) + ")");
            }
            if (parts.empty()) effect = "no measurable harm in this scenario";
            for (std::size_t k = 0; k < parts.size(); ++k) effect += (k ? "; " : "") + parts[k];
        }
        rows.push_back({row.sw, "`" + std::string(row.id) + "`",
                        m->status == RunStatus::diverged ? "diverged" : "finished",
                        seconds(m->settling[kFormationPosition]),
                        num(m->steady[kFormationPosition], 4), num(m->steady[kDisturbance], 4),
                        num(m->steady[kLeaderPosition], 4), percent(mean_saving(*m)), effect});
    }
    r.sections.push_back(
        {"ablation",
         "Ablation: each practical switch of docs/scenario.md section 9 turned back, one at a time",
         "Base runs: `paper` (topology A, no noise) and `paper-topology-b-noise`. Steady values "
         "are means over the "
         "last 100 s (worst follower); `-` where the run diverged.\n\n" +
             table({"switch turned back", "variant", "status", "formation settling",
                    "steady formation (m)", "steady |d^ - d| ", "steady FxTSO bias (m)", "saving",
                    "what happens"},
                   rows)});
}

}  // namespace shoal::compare
