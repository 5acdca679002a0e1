#include "ui/timeline_marks.hpp"

#include <algorithm>
#include <cmath>

namespace shoal {

float StripScale::x(double t) const {
    const double span = t1 - t0;
    const double u = span > 0.0 ? std::clamp((t - t0) / span, 0.0, 1.0) : 0.0;
    return x0 + static_cast<float>(u) * (x1 - x0);
}

double StripScale::t(float x) const {
    const float width = x1 - x0;
    const double u = width > 0.0f ? std::clamp(double(x - x0) / double(width), 0.0, 1.0) : 0.0;
    return t0 + u * (t1 - t0);
}

std::vector<StripMark> cluster_marks(std::vector<MarkItem> items, const StripScale& scale,
                                     float min_gap) {
    std::stable_sort(items.begin(), items.end(),
                     [](const MarkItem& a, const MarkItem& b) { return a.t < b.t; });
    std::vector<StripMark> marks;
    float last_x = 0.0f, sum_x = 0.0f;
    std::size_t applied = 0;
    const auto close = [&] {
        StripMark& m = marks.back();
        m.x = sum_x / float(m.entries.size());
        m.fill = applied == 0                  ? MarkFill::hollow
                 : applied == m.entries.size() ? MarkFill::filled
                                               : MarkFill::mixed;
    };
    for (const MarkItem& item : items) {
        const float x = scale.x(item.t);
        if (marks.empty() || x - last_x > min_gap) {
            if (!marks.empty()) close();
            marks.push_back({x, x, x, {}, item.kind, MarkFill::hollow});
            sum_x = 0.0f, applied = 0;
        }
        last_x = x;
        StripMark& m = marks.back();
        m.x_max = x;
        if (m.kind != item.kind) m.kind = -1;
        m.entries.push_back(item.entry);
        sum_x += x;
        applied += item.applied ? 1 : 0;
    }
    if (!marks.empty()) close();
    return marks;
}

int mark_at(const std::vector<StripMark>& marks, float x, float reach) {
    int best = -1;
    float best_d = reach;
    for (std::size_t k = 0; k < marks.size(); ++k) {
        const float d = std::max({marks[k].x_min - x, x - marks[k].x_max, 0.0f});
        if (d <= best_d) best = int(k), best_d = d;
    }
    return best;
}

}  // namespace shoal
