// The pieces of `shoal compare`'s report: one markdown section per comparison and one verdict per
// claim of the article, built from the runs' metrics (study/compare.cpp assembles them).
#pragma once

#include <string>
#include <vector>

#include "sim/report/metrics.hpp"
#include "study/compare.hpp"

namespace shoal::compare {

// Each comparison: its table (markdown) and its verdicts on the article's claims.
struct Section {
    std::string file;  // tables/<file>.md
    std::string title;
    std::string body;
};

struct Claim {
    std::string claim;
    std::string verdict;  // "reproduces", "partly", "does not reproduce"
    std::string evidence;
};

struct Report {
    std::vector<Section> sections;
    std::vector<Claim> claims;
};

// The runs by id.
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

// Text: numbers ("-" for NaN, "never" for infinity), times, rates, markdown tables.
std::string num(double x, int precision = 3);
std::string seconds(double t);
std::string percent(double rate);
std::string table(const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows);

// Means over the followers; the smallest inter-event time; status or divergence text.
double mean_saving(const RunMetrics& m);
double mean_events(const RunMetrics& m);
double mean_rmse_z(const RunMetrics& m);
double min_interval(const RunMetrics& m);
std::string outcome(const RunMetrics& m);

// The article's own numbers beside shoal's (compare_article.cpp).
void literal(const Suite& s, Report& r);
void table3(const Suite& s, Report& r);
void table4(const Suite& s, Report& r);
void tradeoff(const Suite& s, Report& r);
// Shoal's components against each other and the section 9 switches (compare_checks.cpp).
void observers(const Suite& s, Report& r);
void leader_observer(const Suite& s, Report& r);
void formation(const Suite& s, Report& r);
void compensation(const Suite& s, Report& r);
void ablation(const Suite& s, Report& r);
// The scenario missions' actions: peak error, cut-off times, recovery (compare_timeline.cpp).
void timeline(const Suite& s, Report& r);

}  // namespace shoal::compare
